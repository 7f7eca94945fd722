#include "trainer/core/policy_writer.h"

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace datri::trainer {

void WritePolicyFile(const agents::PolicyFile& file, const std::string& path) {
  for (const auto& t : file.tensors) {
    std::size_t n = 1;
    for (auto s : t.shape) n *= static_cast<std::size_t>(s);
    if (n != t.data.size())
      throw std::invalid_argument("WritePolicyFile: tensor '" + t.name + "' has " +
                                  std::to_string(t.data.size()) + " values for its shape");
  }
  const std::string bytes = agents::SerializePolicyFile(file);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("WritePolicyFile: cannot open " + tmp);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) throw std::runtime_error("WritePolicyFile: write to " + tmp + " failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("WritePolicyFile: cannot rename " + tmp + " to " + path);
}

}  // namespace datri::trainer
