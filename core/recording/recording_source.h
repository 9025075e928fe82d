#pragma once
// The frames of an RGB-D recording on disk, before import (recording/recording_import.h):
// which colour image goes with which depth image, in order. Three layouts are read:
//  - TUM RGB-D: rgb.txt and depth.txt ("timestamp file" per line, '#' comments). Colour and
//    depth are paired by nearest timestamp within a tolerance, each image used at most once, the
//    closest pairs first (as the TUM benchmark's associate.py does); what has no partner is
//    reported, not imported.
//  - Paired folders: color/ (or rgb/, colour/) and depth/ holding images of matching names
//    ("000123.png" and "000123.png", or "000123.jpg" and "000123.png"); a name without its
//    partner is reported.
//  - A single pair: a colour file and a depth file.
// Nothing is decoded here; the import reads and checks every image.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace lchf::recording {

struct RecordingFrame {
  std::string name;                // the colour image's file name (for messages and reports)
  std::filesystem::path colour;
  std::filesystem::path depth;
  std::optional<double> timestamp;  // seconds (TUM: the colour image's)
};

struct RecordingListing {
  std::string layout;                 // "tum", "folders" or "pair"
  std::vector<RecordingFrame> frames;  // in recording order
  std::vector<std::string> unpaired;   // "rgb/1305031102.175304.png: no depth within 0.020 s", ...
};

struct ListingOptions {
  double max_time_difference_s = 0.02;  // TUM: the largest colour-depth gap that still pairs
};

// `sources`: one folder (TUM or paired folders, found by what it holds) or two files (colour,
// depth). Throws DataError naming the file or folder: missing, no known layout, an unreadable
// or malformed list line, no frame at all that pairs.
RecordingListing listRecording(const std::vector<std::filesystem::path>& sources, const ListingOptions& options = {});

}  // namespace lchf::recording
