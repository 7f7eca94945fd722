// Writes a policy file (format in agents/core/policy_file.h) atomically: temp file + rename.
#pragma once

#include <string>

#include "agents/core/policy_file.h"

namespace datri::trainer {

void WritePolicyFile(const agents::PolicyFile& file, const std::string& path);

}  // namespace datri::trainer
