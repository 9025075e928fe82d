// The annotation panel's Proposals tab: the detector (the main window's loaded forests, with the
// detector form's options) run on the registered frames in the background, its detections
// clustered into proposed instances (proposals/instance_proposals.h); each proposal is accepted
// (it becomes an instance, provenance "proposed") or rejected, one action each, or all at once.
// Proposals are drawn as dashed outlines until accepted (annotation_panel_views.cpp).
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>

#include "annotation_panel.h"
#include "annotation_session.h"

namespace lchf::widgets {

QWidget* AnnotationPanel::buildProposalTab() {
  auto* tab = new QWidget;
  auto* layout = new QVBoxLayout(tab);
  auto* run_row = new QHBoxLayout;
  auto* propose = new QPushButton("Propose Instances");
  propose->setToolTip("Detect with the loaded forests in the registered frames and propose one instance per group of "
                      "detections that agree in the world (in the background; Cancel stops it)");
  proposal_frames_ = new QSpinBox;
  proposal_frames_->setRange(0, 1000);
  proposal_frames_->setValue(proposals::ProposalOptions{}.max_frames);
  proposal_frames_->setSpecialValueText("all");
  proposal_frames_->setPrefix("in ");
  proposal_frames_->setSuffix(" frames");
  proposal_frames_->setToolTip("Registered frames to detect in, spread evenly over the sequence (each costs one "
                               "detection per object)");
  run_row->addWidget(propose);
  run_row->addWidget(proposal_frames_);
  run_row->addStretch(1);
  proposal_label_ = new QLabel("Load forests (Detector dock), register the frames, then Propose Instances.");
  proposal_label_->setWordWrap(true);
  proposal_table_ = new QTableWidget(0, 5);
  proposal_table_->setHorizontalHeaderLabels({"Proposal", "Object", "Support", "Fit", "Score"});
  proposal_table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  proposal_table_->setSelectionMode(QAbstractItemView::SingleSelection);
  proposal_table_->verticalHeader()->setVisible(false);
  proposal_table_->setToolTip("Support: frames whose detections agree, of the frames that see it. Fit: share of its "
                              "pixels the measured depth confirms (median over those frames)");
  auto* decide_row = new QHBoxLayout;
  auto* accept = new QPushButton("Accept");
  accept->setToolTip("The selected proposal becomes an instance (provenance \"proposed\"); refine it by ICP as any other");
  auto* reject = new QPushButton("Reject");
  auto* accept_all = new QPushButton("Accept All");
  auto* reject_all = new QPushButton("Reject All");
  decide_row->addWidget(accept);
  decide_row->addWidget(reject);
  decide_row->addWidget(accept_all);
  decide_row->addWidget(reject_all);
  layout->addLayout(run_row);
  layout->addWidget(proposal_label_);
  layout->addWidget(proposal_table_, 1);
  layout->addLayout(decide_row);

  connect(propose, &QPushButton::clicked, this, &AnnotationPanel::proposeInstances);
  connect(proposal_table_, &QTableWidget::cellClicked, this,
          [this](int row, int) { selectProposal(proposal_table_->item(row, 0)->data(Qt::UserRole).toInt()); });
  connect(accept, &QPushButton::clicked, this, [this] { acceptProposal(selected_proposal_); });
  connect(reject, &QPushButton::clicked, this, [this] { rejectProposal(selected_proposal_); });
  connect(accept_all, &QPushButton::clicked, this, &AnnotationPanel::acceptAllProposals);
  connect(reject_all, &QPushButton::clicked, this, [this] {
    if (session_->project().proposals.empty()) return;
    session_->apply("Reject all proposals", [](annotation::AnnotationProject& p) { p.proposals.clear(); });
  });
  return tab;
}

void AnnotationPanel::refreshProposalTable() {
  if (proposal_table_ == nullptr) return;
  proposal_table_->setRowCount(0);
  for (const auto& [id, p] : session_->project().proposals) {
    const int row = proposal_table_->rowCount();
    proposal_table_->insertRow(row);
    auto* name = cell(QString("P%1").arg(id));
    name->setData(Qt::UserRole, id);
    proposal_table_->setItem(row, 0, name);
    proposal_table_->setItem(row, 1, cell(QString::number(p.obj_id)));
    proposal_table_->setItem(row, 2, cell(QString("%1 of %2").arg(p.support.size()).arg(p.frames_in_view)));
    proposal_table_->setItem(row, 3, cell(QString("%1%").arg(100.0 * p.fit, 0, 'f', 0), p.fit < 0.7));
    proposal_table_->setItem(row, 4, cell(QString::number(p.score, 'f', 3)));
    if (id == selected_proposal_) proposal_table_->selectRow(row);
  }
}

bool AnnotationPanel::proposeInstances() {
  if (!dataset_) return false;
  const DetectorInputs inputs = detector_source_ ? detector_source_() : DetectorInputs{};
  if (inputs.forests.empty()) {
    showError("Load forests first (Detector dock: Load Forests...)");
    return false;
  }
  const annotation::AnnotationProject project = session_->project();
  if (project.cameras.empty()) {
    showError("Register the frames first (Keypoints tab: Track Cameras)");
    return false;
  }
  if (const std::string problem = inputs.options.validate(); !problem.empty()) {
    showError("Detector options: " + QString::fromStdString(problem));
    return false;
  }
  proposals::ProposalOptions options;
  options.max_frames = proposal_frames_->value();
  const auto dataset = dataset_;
  auto run = std::make_shared<proposals::ProposalRun>();
  const int frames = static_cast<int>(proposals::proposalFrames(project, options.max_frames).size());
  return startTask(QString("Proposing instances with %1 forest(s) in %2 frame(s)").arg(inputs.forests.size()).arg(frames),
                   [dataset, project, inputs, options, run](ProgressSink* progress) {
                     // Each object prepared once (pose-search tables, render meshes) for all frames.
                     const auto objects = detector::prepareDetectorModels(inputs.forests, inputs.models, inputs.options);
                     *run = proposals::proposeInstances(*dataset, project, objects, inputs.options, options, progress);
                   },
                   [this, run] {
                     proposal_run_ = *run;
                     const std::string now = annotation::timestampNow();
                     std::vector<annotation::InstanceProposal> found = run->proposals;
                     for (auto& p : found) p.timestamp = now;
                     selected_proposal_ = 0;
                     session_->apply(QString("Propose instances (%1)").arg(found.size()),
                                     [&](annotation::AnnotationProject& p) { proposals::setProposals(&p, found); });
                     int skipped = 0;
                     for (const auto& f : run->frames) skipped += !f.failure.empty();
                     const QString text =
                         QString("%1 proposal(s) from %2 valid detection(s) in %3 frame(s) (%4 s)%5; left out: %6 with "
                                 "too little support, %7 with a poor fit, %8 overlapping a better one, %9 already annotated")
                             .arg(run->proposals.size()).arg(run->detections).arg(run->frames.size())
                             .arg(run->detect_seconds, 0, 'f', 1)
                             .arg(skipped > 0 ? QString(", %1 frame(s) unreadable").arg(skipped) : QString())
                             .arg(run->too_little_support).arg(run->poor_fit).arg(run->duplicates).arg(run->already_annotated);
                     proposal_label_->setText(text);
                     showStatus(text);
                   });
}

int AnnotationPanel::acceptProposal(int proposal_id) {
  if (!session_->project().proposals.contains(proposal_id)) return 0;
  int instance_id = 0;
  session_->apply(QString("Accept proposal P%1").arg(proposal_id), [&](annotation::AnnotationProject& p) {
    instance_id = proposals::acceptProposal(&p, proposal_id, annotation::timestampNow());
  });
  selectInstance(instance_id);
  return instance_id;
}

int AnnotationPanel::acceptAllProposals() {
  const int pending = static_cast<int>(session_->project().proposals.size());
  if (pending == 0) return 0;
  int accepted = 0;
  session_->apply(QString("Accept all %1 proposals").arg(pending), [&](annotation::AnnotationProject& p) {
    accepted = proposals::acceptAllProposals(&p, annotation::timestampNow());
  });
  showStatus(QString("%1 proposal(s) accepted: refine each by ICP (Instances tab)").arg(accepted));
  return accepted;
}

bool AnnotationPanel::rejectProposal(int proposal_id) {
  if (!session_->project().proposals.contains(proposal_id)) return false;
  session_->apply(QString("Reject proposal P%1").arg(proposal_id),
                  [&](annotation::AnnotationProject& p) { proposals::rejectProposal(&p, proposal_id); });
  return true;
}

void AnnotationPanel::selectProposal(int proposal_id) {
  selected_proposal_ = session_->project().proposals.contains(proposal_id) ? proposal_id : 0;
  refreshProposalTable();
  refreshViews();
}

}  // namespace lchf::widgets
