#pragma once
// The hypotheses of one detection iteration as a table: object, score, the iteration it was
// first seen, validity, translation, rotation and, when the frame has ground truth, the pose
// error (ADD, or ADI for symmetric objects) and whether it is a true positive (the paper's
// protocol over the valid hypotheses, as lchf eval: greedy one-to-one by score, error <= 0.15 x
// diameter; rejected ones show the error to the nearest instance only).
#include <QTableWidget>
#include <vector>

#include "dataset/dataset.h"
#include "lchf/detector.h"

namespace lchf::widgets {

struct HypothesisRow {
  int object_index = 0;      // into FrameDetection::objects
  int hypothesis_index = 0;  // into that object's iteration hypotheses
  const detector::Hypothesis* hypothesis = nullptr;
  double error_mm = -1.0;    // -1 without ground truth
  bool true_positive = false;
};

// Rows for the hypotheses of `per_object[k]` (k = object index), matched against `frame.gt`.
std::vector<HypothesisRow> hypothesisRows(const std::vector<const std::vector<detector::Hypothesis>*>& per_object,
                                          const Frame& frame, const Dataset& dataset);

class HypothesisTable : public QTableWidget {
  Q_OBJECT
 public:
  explicit HypothesisTable(QWidget* parent = nullptr);
  void setRows(const std::vector<HypothesisRow>& rows, bool has_ground_truth);
  const std::vector<HypothesisRow>& rows() const { return rows_; }
  int selectedRow() const;

 signals:
  void rowSelected(int row);  // -1: none

 private:
  std::vector<HypothesisRow> rows_;
};

}  // namespace lchf::widgets
