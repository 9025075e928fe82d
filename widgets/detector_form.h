#pragma once
// The detector's parameters as a form made from the core's option table
// (lchf/detector_option_table.h): one field per option, its limits the table's, its help (with
// the default and the presets' values) as tooltip, its object name the member's; the rarely
// changed ones under "More options". Validated by the core's own DetectorOptions::validate().
#include <QWidget>
#include <memory>
#include <string>

#include "lchf/detector.h"
#include "option_fields.h"

class QComboBox;

namespace lchf::widgets {

class DetectorForm : public QWidget {
  Q_OBJECT
 public:
  explicit DetectorForm(QWidget* parent = nullptr);
  detector::DetectorOptions options() const;
  void setOptions(const detector::DetectorOptions& options);
  void setIterations(int iterations);
  // Sets every field to the named preset (lchf/detector_presets.h) and shows it in the menu.
  void applyPreset(const std::string& name);

 signals:
  void changed();

 private:
  detector::DetectorOptions base_;  // the last options set, for the members without a field (keep_trace)
  QComboBox* preset_ = nullptr;
  std::unique_ptr<OptionFields<detector::DetectorOptions>> fields_;  // one per row of the option table
};

}  // namespace lchf::widgets
