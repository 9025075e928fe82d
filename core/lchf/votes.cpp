#include "lchf/votes.h"

namespace lchf::detector::detail {

Workspace& threadWorkspace() {
  thread_local Workspace workspace;
  return workspace;
}

}  // namespace lchf::detector::detail
