#pragma once
// The studio's detection state, apart from the windows that show it (3D Slicer's logic/widget
// split): the loaded forests (one per object), the detections of the frames detected so far,
// and the objects prepared for the current detector options (lchf/detector_model.h). Every
// change of the forests, the options or the dataset starts a new generation; results of work
// started in an older one are dropped when they arrive. GUI thread only: workers hand their
// results over with a queued call to store()/keepPrepared(), which check the generation.
#include <QObject>
#include <QString>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "lchf/detect_frame.h"
#include "lchf/detector_model.h"
#include "lchf/forest.h"

namespace lchf::widgets {

class DetectionModel : public QObject {
  Q_OBJECT
 public:
  struct LoadedForest {
    std::shared_ptr<const detector::Forest> forest;
    QString path;
  };
  using Detections = std::map<std::pair<int, int>, std::shared_ptr<const detector::FrameDetection>>;  // (scene, im)
  using Prepared = std::shared_ptr<const std::vector<detector::DetectorModel>>;

  explicit DetectionModel(QObject* parent = nullptr) : QObject(parent) {}

  const std::vector<LoadedForest>& forests() const { return forests_; }
  // A forest for an object replaces the one loaded for it before.
  void setForest(std::shared_ptr<const detector::Forest> forest, const QString& path);
  void removeForest(int index);
  // The loaded forests (how many of their trees vote is DescentOptions::trees).
  std::vector<std::shared_ptr<const detector::Forest>> votingForests() const;

  int generation() const { return generation_; }
  // Forgets the detections and the prepared objects: a new generation.
  void clear();
  const Detections& detections() const { return detections_; }
  std::shared_ptr<const detector::FrameDetection> detection(int scene_id, int im_id) const;
  // Keeps a detection made in `generation`; false (dropped) when that generation is over.
  bool store(int generation, int scene_id, int im_id, std::shared_ptr<const detector::FrameDetection> detection);

  Prepared prepared() const;  // of the current generation, else null (the next task prepares them)
  void keepPrepared(Prepared objects, int generation);

 signals:
  void forestsChanged();  // after setForest and removeForest (and so a new generation)
  void detectionStored(int scene_id, int im_id);

 private:
  std::vector<LoadedForest> forests_;
  Detections detections_;
  int generation_ = 0;
  Prepared prepared_;
  int prepared_generation_ = -1;
};

}  // namespace lchf::widgets
