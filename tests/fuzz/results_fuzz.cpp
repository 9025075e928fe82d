// Results CSVs and the frame lists beside them (dataset/results_csv.h, dataset/frame_list.h)
// on any bytes: the first byte picks the kind.
#include "dataset/frame_list.h"
#include "dataset/results_csv.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const bool csv = data[0] % 2 == 0;
  const auto path = lchf::fuzz::asFile(data + 1, size - 1, csv ? "results.csv" : "results.csv.frames.json");
  lchf::fuzz::expectReturnOrDataError([&] {
    if (csv) {
      const auto rows = lchf::readResultsCsv(path);
      if (lchf::resultsCsvRowLines(path).size() != rows.size()) {
        std::fprintf(stderr, "finding: the row lines do not match the rows read\n");
        std::abort();
      }
    } else {
      lchf::readFrameList(path);
    }
  });
  return 0;
}
