#include "hypothesis_table.h"

#include <QHeaderView>
#include <Eigen/Geometry>

#include "eval/matching.h"
#include "eval/pose_error.h"

namespace lchf::widgets {

std::vector<HypothesisRow> hypothesisRows(const std::vector<const std::vector<detector::Hypothesis>*>& per_object,
                                          const Frame& frame, const Dataset& dataset) {
  std::vector<HypothesisRow> rows;
  for (size_t k = 0; k < per_object.size(); ++k) {
    for (size_t i = 0; i < per_object[k]->size(); ++i) {
      rows.push_back({static_cast<int>(k), static_cast<int>(i), &(*per_object[k])[i]});
    }
  }
  if (frame.gt.empty()) return rows;
  // Per object: greedy one-to-one matching by score, as lchf eval does.
  std::map<int, std::vector<size_t>> by_object;
  for (size_t r = 0; r < rows.size(); ++r) by_object[rows[r].hypothesis->obj_id].push_back(r);
  for (auto& [obj_id, members] : by_object) {
    if (!dataset.modelsInfo().count(obj_id)) continue;
    const auto model = dataset.model(obj_id);
    const auto points = eval::evaluationPoints(*model);
    const ModelInfo& info = dataset.modelsInfo().at(obj_id);
    const bool symmetric = info.isSymmetric();
    std::vector<eval::GtForMatching> gt;
    for (size_t g = 0; g < frame.gt.size(); ++g) {
      if (frame.gt[g].obj_id != obj_id) continue;
      eval::GtForMatching m{frame.gt[g]};
      if (g < frame.gt_info.size()) m.visib_fract = frame.gt_info[g].visib_fract;
      gt.push_back(m);
    }
    std::vector<ResultRow> detections;
    for (size_t r : members) {
      const auto* h = rows[r].hypothesis;
      if (!h->valid) continue;  // as lchf detect writes only valid ones, lchf eval scores only those
      // The row index travels in im_id so the matched rows can be found again.
      detections.push_back({0, static_cast<int>(r), obj_id, h->score, h->cam_from_model, 0.0});
    }
    const eval::ImageMatch match = eval::matchImage(detections, gt, info.diameter, eval::MatchOptions{},
                                                    [&](const ResultRow& d, const GtInstance& g) {
                                                      return eval::poseError(points, symmetric, d.cam_from_model, g.cam_from_model);
                                                    });
    for (const auto& m : match.detections) {
      HypothesisRow& row = rows[static_cast<size_t>(m.detection.im_id)];
      row.error_mm = m.error_mm;
      row.true_positive = m.true_positive;
    }
  }
  return rows;
}

HypothesisTable::HypothesisTable(QWidget* parent) : QTableWidget(parent) {
  setColumnCount(9);
  setHorizontalHeaderLabels({"obj", "score", "first it.", "valid", "x mm", "y mm", "z mm", "rotation", "ADD mm"});
  horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  verticalHeader()->setVisible(false);
  setSelectionBehavior(QAbstractItemView::SelectRows);
  setSelectionMode(QAbstractItemView::SingleSelection);
  setEditTriggers(QAbstractItemView::NoEditTriggers);
  setToolTip("Hypotheses of the selected iteration; click one to highlight it in every view");
  connect(this, &QTableWidget::itemSelectionChanged, this, [this] { emit rowSelected(selectedRow()); });
}

int HypothesisTable::selectedRow() const {
  const auto selected = selectionModel()->selectedRows();
  return selected.isEmpty() ? -1 : selected.first().row();
}

void HypothesisTable::setRows(const std::vector<HypothesisRow>& rows, bool has_ground_truth) {
  const int keep = selectedRow();
  blockSignals(true);
  rows_ = rows;
  setRowCount(static_cast<int>(rows.size()));
  for (int r = 0; r < rowCount(); ++r) {
    const detector::Hypothesis& h = *rows[r].hypothesis;
    const Eigen::AngleAxisd aa(h.cam_from_model.rotation);
    const Eigen::Vector3d& t = h.cam_from_model.translation;
    QString error = "-";
    if (has_ground_truth && rows[r].error_mm >= 0) {
      error = QString("%1 %2").arg(rows[r].error_mm, 0, 'f', 1).arg(rows[r].true_positive ? "TP" : "FP");
    } else if (has_ground_truth && h.valid) {
      error = "FP";
    }
    const QStringList cells = {QString::number(h.obj_id), QString::number(h.score, 'f', 3), QString::number(h.first_iteration),
                               h.valid ? "yes" : "no", QString::number(t.x(), 'f', 1), QString::number(t.y(), 'f', 1),
                               QString::number(t.z(), 'f', 1),
                               QString("%1 deg (%2, %3, %4)").arg(aa.angle() * 180.0 / M_PI, 0, 'f', 1)
                                   .arg(aa.axis().x(), 0, 'f', 2).arg(aa.axis().y(), 0, 'f', 2).arg(aa.axis().z(), 0, 'f', 2),
                               error};
    for (int c = 0; c < cells.size(); ++c) {
      auto* item = new QTableWidgetItem(cells[c]);
      if (!h.valid) item->setForeground(QColor(140, 140, 140));
      if (c == 8 && rows[r].true_positive) item->setForeground(QColor(40, 170, 60));
      setItem(r, c, item);
    }
  }
  if (keep >= 0 && keep < rowCount()) selectRow(keep);
  blockSignals(false);
}

}  // namespace lchf::widgets
