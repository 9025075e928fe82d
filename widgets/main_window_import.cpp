// File > Import Recording...: a recording into a new BOP scene, in the background, then that
// scene opened in the Annotate tab.
#include <QComboBox>
#include <QStatusBar>
#include <QTabWidget>

#include "annotation_panel.h"
#include "background_task.h"
#include "import_recording_dialog.h"
#include "main_window.h"

namespace lchf::widgets {

void MainWindow::showImportDialog() {
  ImportRecordingDialog dialog(dataset_ ? QString::fromStdString(dataset_->root().string()) : QString(), this);
  if (dialog.exec() != QDialog::Accepted) return;
  importRecording(dialog.sources(), dialog.options(), dialog.maxTimeDifference());
}

bool MainWindow::importRecording(const std::vector<std::filesystem::path>& sources, const recording::ImportOptions& options,
                                 double max_time_difference_s) {
  auto summary = std::make_shared<recording::ImportSummary>();
  return startTask("Importing the recording",
                   [sources, options, max_time_difference_s, summary](ProgressSink* progress) {
                     recording::ListingOptions listing;
                     listing.max_time_difference_s = max_time_difference_s;
                     *summary = recording::importRecording(recording::listRecording(sources, listing), options, progress);
                   },
                   [this, options, summary] {
                     if (!openDataset(QString::fromStdString(options.dataset.string()))) return;
                     const int index = scene_combo_->findData(summary->scene_id);
                     if (index >= 0) scene_combo_->setCurrentIndex(index);  // selects the scene
                     tabs_->setCurrentWidget(annotation_);
                     statusBar()->showMessage(QString("Imported %1 frames into scene %2%3%4; next: Track Cameras in the Keypoints tab")
                                    .arg(summary->frames)
                                    .arg(summary->scene_id)
                                    .arg(summary->undistorted ? ", undistorted" : "")
                                    .arg(summary->skipped.empty() ? QString()
                                                                  : QString(", %1 images left out (scene_source.json)")
                                                                        .arg(summary->skipped.size())));
                   });
}

}  // namespace lchf::widgets
