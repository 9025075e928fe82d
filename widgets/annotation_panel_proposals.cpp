// The annotation panel's proposals: the Proposals tab (proposal_tool.h) does the work; these
// are the panel's own entry points to it (the main window and the tests call them).
#include <QSpinBox>
#include <QTableWidget>

#include "annotation_panel.h"

namespace lchf::widgets {

void AnnotationPanel::setDetectorSource(std::function<DetectorInputs()> source) { proposals_->setDetectorSource(std::move(source)); }
bool AnnotationPanel::proposeInstances() { return proposals_->propose(); }
int AnnotationPanel::acceptProposal(int proposal_id) { return proposals_->accept(proposal_id); }
int AnnotationPanel::acceptAllProposals() { return proposals_->acceptAll(); }
bool AnnotationPanel::rejectProposal(int proposal_id) { return proposals_->reject(proposal_id); }
void AnnotationPanel::selectProposal(int proposal_id) { proposals_->select(proposal_id); }
int AnnotationPanel::selectedProposal() const { return proposals_->selected(); }
const proposals::ProposalRun& AnnotationPanel::lastProposalRun() const { return proposals_->lastRun(); }
QTableWidget* AnnotationPanel::proposalTable() const { return proposals_->table(); }
QSpinBox* AnnotationPanel::proposalFramesField() const { return proposals_->framesField(); }

}  // namespace lchf::widgets
