#pragma once
// Segmenter interface (DESIGN.md "segmentation"): one frame in, orslam label ids out.
// Implementations: label files from a folder, the sequence's own ground truth, and
// an ONNX network run through OpenCV DNN.
#include <string>

#include <opencv2/core.hpp>

namespace orslam {

// What a segmenter may read for one frame. Images a segmenter does not need may be
// empty; the caller fills those that segmenter_needs() names.
struct SegmenterInput {
  double timestamp = 0.0;  // the colour image's timestamp
  cv::Size color_size;     // output resolution (the colour image's)
  cv::Mat ir;              // CV_16UC1
  cv::Mat rgb;             // CV_8UC3, BGR as read by OpenCV
  cv::Mat labels;          // CV_8UC1 ground truth, for the ground-truth segmenter
};

// Which images of a frame a segmenter reads.
struct SegmenterNeeds {
  bool ir = false;
  bool rgb = false;
  bool labels = false;
};

class Segmenter {
 public:
  virtual ~Segmenter() = default;
  // CV_8UC1 orslam label ids (io/rig.h LabelId) of size input.color_size.
  virtual cv::Mat segment(const SegmenterInput& input) = 0;
  virtual SegmenterNeeds needs() const = 0;
  virtual std::string name() const = 0;
};

}  // namespace orslam
