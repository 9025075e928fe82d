#include "proposal_tool.h"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>

#include "annotation/project.h"
#include "annotation_session.h"
#include "table_cell.h"

namespace lchf::widgets {

ProposalTool::ProposalTool(AnnotationContext& context, QWidget* parent) : QWidget(parent), context_(context) {
  auto* layout = new QVBoxLayout(this);
  auto* run_row = new QHBoxLayout;
  auto* propose = new QPushButton("Propose Instances");
  propose->setToolTip("Detect with the loaded forests in the registered frames and propose one instance per group of "
                      "detections that agree in the world (in the background; Cancel stops it)");
  frames_ = new QSpinBox;
  frames_->setRange(0, 1000);
  frames_->setValue(proposals::ProposalOptions{}.max_frames);
  frames_->setSpecialValueText("all");
  frames_->setPrefix("in ");
  frames_->setSuffix(" frames");
  frames_->setToolTip("Registered frames to detect in, spread evenly over the sequence (each costs one "
                               "detection per object)");
  run_row->addWidget(propose);
  run_row->addWidget(frames_);
  run_row->addStretch(1);
  label_ = new QLabel("Load forests (Detector dock), register the frames, then Propose Instances.");
  label_->setWordWrap(true);
  table_ = new QTableWidget(0, 5);
  table_->setHorizontalHeaderLabels({"Proposal", "Object", "Support", "Fit", "Score"});
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->verticalHeader()->setVisible(false);
  table_->setToolTip("Support: frames whose detections agree, of the frames that see it. Fit: share of its "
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
  layout->addWidget(label_);
  layout->addWidget(table_, 1);
  layout->addLayout(decide_row);

  connect(propose, &QPushButton::clicked, this, &ProposalTool::propose);
  connect(table_, &QTableWidget::cellClicked, this,
          [this](int row, int) { select(table_->item(row, 0)->data(Qt::UserRole).toInt()); });
  connect(accept, &QPushButton::clicked, this, [this] { this->accept(selected_); });
  connect(reject, &QPushButton::clicked, this, [this] { this->reject(selected_); });
  connect(accept_all, &QPushButton::clicked, this, &ProposalTool::acceptAll);
  connect(reject_all, &QPushButton::clicked, this, [this] {
    if (context_.session()->project().proposals.empty()) return;
    context_.session()->apply("Reject all proposals", [](annotation::AnnotationProject& p) { p.proposals.clear(); });
  });
}

void ProposalTool::refresh() {
  const auto& pending = context_.session()->project().proposals;
  if (selected_ != 0 && !pending.contains(selected_)) selected_ = 0;
  table_->setRowCount(0);
  for (const auto& [id, p] : pending) {
    const int row = table_->rowCount();
    table_->insertRow(row);
    auto* name = readOnlyCell(QString("P%1").arg(id));
    name->setData(Qt::UserRole, id);
    table_->setItem(row, 0, name);
    table_->setItem(row, 1, readOnlyCell(QString::number(p.obj_id)));
    table_->setItem(row, 2, readOnlyCell(QString("%1 of %2").arg(p.support.size()).arg(p.frames_in_view)));
    table_->setItem(row, 3, readOnlyCell(QString("%1%").arg(100.0 * p.fit, 0, 'f', 0), p.fit < 0.7));
    table_->setItem(row, 4, readOnlyCell(QString::number(p.score, 'f', 3)));
    if (id == selected_) table_->selectRow(row);
  }
}

bool ProposalTool::propose() {
  if (!context_.dataset()) return false;
  const DetectorInputs inputs = detector_source_ ? detector_source_() : DetectorInputs{};
  if (inputs.forests.empty()) {
    context_.showError("Load forests first (Detector dock: Load Forests...)");
    return false;
  }
  const annotation::AnnotationProject project = context_.session()->project();
  if (project.cameras.empty()) {
    context_.showError("Register the frames first (Keypoints tab: Track Cameras)");
    return false;
  }
  if (const std::string problem = inputs.options.validate(); !problem.empty()) {
    context_.showError("Detector options: " + QString::fromStdString(problem));
    return false;
  }
  proposals::ProposalOptions options;
  options.max_frames = frames_->value();
  const auto dataset = context_.dataset();
  auto run = std::make_shared<proposals::ProposalRun>();
  const int frames = static_cast<int>(proposals::proposalFrames(project, options.max_frames).size());
  return context_.startTask(QString("Proposing instances with %1 forest(s) in %2 frame(s)").arg(inputs.forests.size()).arg(frames),
                   [dataset, project, inputs, options, run](ProgressSink* progress) {
                     // Each object prepared once (pose-search tables, render meshes) for all frames.
                     const auto objects = detector::prepareDetectorModels(inputs.forests, inputs.models, inputs.options);
                     *run = proposals::proposeInstances(*dataset, project, objects, inputs.options, options, progress);
                   },
                   [this, run] {
                     run_ = *run;
                     const std::string now = annotation::timestampNow();
                     std::vector<annotation::InstanceProposal> found = run->proposals;
                     for (auto& p : found) p.timestamp = now;
                     selected_ = 0;
                     context_.session()->apply(QString("Propose instances (%1)").arg(found.size()),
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
                     label_->setText(text);
                     context_.showStatus(text);
                   });
}

int ProposalTool::accept(int proposal_id) {
  if (!context_.session()->project().proposals.contains(proposal_id)) return 0;
  int instance_id = 0;
  context_.session()->apply(QString("Accept proposal P%1").arg(proposal_id), [&](annotation::AnnotationProject& p) {
    instance_id = proposals::acceptProposal(&p, proposal_id, annotation::timestampNow());
  });
  context_.selectInstance(instance_id);
  return instance_id;
}

int ProposalTool::acceptAll() {
  const int pending = static_cast<int>(context_.session()->project().proposals.size());
  if (pending == 0) return 0;
  int accepted = 0;
  context_.session()->apply(QString("Accept all %1 proposals").arg(pending), [&](annotation::AnnotationProject& p) {
    accepted = proposals::acceptAllProposals(&p, annotation::timestampNow());
  });
  context_.showStatus(QString("%1 proposal(s) accepted: refine each by ICP (Instances tab)").arg(accepted));
  return accepted;
}

bool ProposalTool::reject(int proposal_id) {
  if (!context_.session()->project().proposals.contains(proposal_id)) return false;
  context_.session()->apply(QString("Reject proposal P%1").arg(proposal_id),
                  [&](annotation::AnnotationProject& p) { proposals::rejectProposal(&p, proposal_id); });
  return true;
}

void ProposalTool::select(int proposal_id) {
  selected_ = context_.session()->project().proposals.contains(proposal_id) ? proposal_id : 0;
  refresh();
  context_.refreshViews();
}

}  // namespace lchf::widgets
