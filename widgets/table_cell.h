#pragma once
// A read-only table cell, red when `warn`: the cells of the annotation tools' tables.
#include <QColor>
#include <QString>
#include <QTableWidgetItem>

namespace lchf::widgets {

inline QTableWidgetItem* readOnlyCell(const QString& text, bool warn = false) {
  auto* item = new QTableWidgetItem(text);
  item->setFlags(Qt::ItemIsSelectable | Qt::ItemIsEnabled);
  if (warn) item->setForeground(QColor(230, 70, 60));
  return item;
}

}  // namespace lchf::widgets
