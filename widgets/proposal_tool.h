#pragma once
// The annotation panel's Proposals tab: the detector (the main window's loaded forests, with the
// detector form's options) run on the registered frames in the background, its detections
// clustered into proposed instances (proposals/instance_proposals.h); each proposal is accepted
// (it becomes an instance, provenance "proposed") or rejected, one action each, or all at once.
// The proposals live in the project (undoable); the panel draws them as dashed outlines until
// accepted (annotation_panel_views.cpp), the selected one highlighted.
#include <QWidget>
#include <functional>
#include <memory>
#include <vector>

#include "annotation_context.h"
#include "lchf/detect_frame.h"
#include "proposals/instance_proposals.h"

class QLabel;
class QSpinBox;
class QTableWidget;

namespace lchf::widgets {

class ProposalTool : public QWidget {
  Q_OBJECT
 public:
  // The forests, meshes and detector options come from a source asked when Propose Instances
  // is pressed.
  struct DetectorInputs {
    std::vector<std::shared_ptr<const detector::Forest>> forests;
    detector::ModelLookup models;
    detector::DetectorOptions options;
  };

  explicit ProposalTool(AnnotationContext& context, QWidget* parent = nullptr);

  void setDetectorSource(std::function<DetectorInputs()> source) { detector_source_ = std::move(source); }
  bool propose();  // in the background; the proposals replace the pending ones (one undoable edit)
  int accept(int proposal_id);  // the new instance's id (selected), 0 when there is no such proposal
  int acceptAll();              // how many (one undoable edit)
  bool reject(int proposal_id);
  void select(int proposal_id);
  int selected() const { return selected_; }
  const proposals::ProposalRun& lastRun() const { return run_; }
  // The project changed (an edit, undo or redo): the table, and the selection if it is gone.
  void refresh();

  QTableWidget* table() const { return table_; }
  QSpinBox* framesField() const { return frames_; }

 private:
  AnnotationContext& context_;
  std::function<DetectorInputs()> detector_source_;
  proposals::ProposalRun run_;  // the last run's report
  int selected_ = 0;
  QTableWidget* table_ = nullptr;
  QSpinBox* frames_ = nullptr;
  QLabel* label_ = nullptr;
};

}  // namespace lchf::widgets
