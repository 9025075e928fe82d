#pragma once
// The detector's parameters as a form: one field per DetectorOptions member a user tunes, with
// its meaning as tooltip; validated by the core's own DetectorOptions::validate().
#include <QWidget>
#include <string>

#include "lchf/detector.h"

class QCheckBox;
class QDoubleSpinBox;
class QSpinBox;
class QComboBox;

namespace lchf::widgets {

class DetectorForm : public QWidget {
  Q_OBJECT
 public:
  explicit DetectorForm(QWidget* parent = nullptr);
  detector::DetectorOptions options() const;
  void setOptions(const detector::DetectorOptions& options);
  // Trees of each forest that vote (the first n; 0: all).
  int maxTrees() const;
  void setIterations(int iterations);
  // Sets every field to the named preset (lchf/detector_presets.h) and shows it in the menu.
  void applyPreset(const std::string& name);

 signals:
  void changed();

 private:
  detector::DetectorOptions base_;  // the last options set, for the members without a field
  QComboBox* preset_ = nullptr;
  QSpinBox* iterations_ = nullptr;
  QSpinBox* trees_ = nullptr;
  QSpinBox* trees_per_iteration_ = nullptr;
  QDoubleSpinBox* update_rate_ = nullptr;
  QSpinBox* hypotheses_ = nullptr;
  QSpinBox* stride_ = nullptr;
  QDoubleSpinBox* min_score_ = nullptr;
  QSpinBox* verify_ = nullptr;
  QSpinBox* pose_search_ = nullptr;
  QSpinBox* axis_turns_ = nullptr;
  QSpinBox* explain_away_ = nullptr;
  QCheckBox* verify_iterations_ = nullptr;
  QComboBox* in_plane_search_ = nullptr;
  QDoubleSpinBox* min_verification_ = nullptr;
  QCheckBox* silhouette_scoring_ = nullptr;
  QDoubleSpinBox* min_contrast_ = nullptr;
  QCheckBox* background_prior_ = nullptr;
  QCheckBox* icp_ = nullptr;
  QSpinBox* seed_ = nullptr;
};

}  // namespace lchf::widgets
