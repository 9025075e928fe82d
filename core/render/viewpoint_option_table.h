#pragma once
// The ViewpointOptions a user sets, declared once as data (util/option_table.h): their
// validate() and, lifted into the training request's table (lchf/train_option_table.h), the
// flags of `lchf train` and the studio's Train Forest form.
#include <vector>

#include "render/viewpoints.h"
#include "util/option_table.h"

namespace lchf {

const std::vector<OptionSpec<ViewpointOptions>>& viewpointOptionTable();

}  // namespace lchf
