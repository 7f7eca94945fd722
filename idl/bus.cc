#include "idl/bus.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>


namespace datri::bus {
namespace {

std::string Lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

const char* Env(const char* name) {
  const char* v = std::getenv(name);
  return (v != nullptr && *v != '\0') ? v : nullptr;
}

bool ParseSwitch(const char* name, const char* value) {
  const std::string v = Lower(value);
  if (v == "on" || v == "1" || v == "true") return true;
  if (v == "off" || v == "0" || v == "false") return false;
  throw std::runtime_error(std::string("datri bus: ") + name + "='" + value +
                           "' is not on or off");
}

// `name` in `dir`, absolute; throws naming `what` when it does not exist.
std::string ExistingFile(const std::filesystem::path& dir, const std::string& name,
                         const std::string& what) {
  const std::filesystem::path p = std::filesystem::absolute(dir / name);
  if (!std::filesystem::is_regular_file(p)) {
    throw std::runtime_error("datri bus: DDS Security " + what + " '" + p.string() +
                             "' not found (deploy/security/make-certs.sh makes the files)");
  }
  return p.string();
}

}  // namespace

SecurityFiles ResolveSecurityFiles(const SecurityOptions& security) {
  if (security.dir.empty()) {
    throw std::runtime_error("datri bus: DDS Security is on but no folder of certificates is "
                             "given (system.security.dir, DATRI_DDS_SECURITY_DIR)");
  }
  if (security.identity.empty()) {
    throw std::runtime_error("datri bus: DDS Security is on but the participant has no identity");
  }
  const std::filesystem::path dir(security.dir);
  const std::filesystem::path own = dir / security.identity;
  SecurityFiles f;
  f.identity_ca = ExistingFile(dir, "ca.pem", "CA certificate");
  f.permissions_ca = f.identity_ca;
  f.governance = ExistingFile(dir, "governance.p7s", "governance");
  f.certificate = ExistingFile(own, "cert.pem", "certificate of " + security.identity);
  f.private_key = ExistingFile(own, "key.pem", "private key of " + security.identity);
  f.permissions = ExistingFile(own, "permissions.p7s", "permissions of " + security.identity);
  return f;
}

Backend ParseBackend(std::string_view name) {
  const std::string n = Lower(name);
  if (n == "fastdds" || n == "fast" || n == "fastrtps") return Backend::kFastDds;
  if (n == "cyclonedds" || n == "cyclone") return Backend::kCycloneDds;
  if (n == "inproc") return Backend::kInproc;
  throw std::runtime_error("datri bus: unknown backend '" + std::string(name) +
                           "' (expected fastdds, cyclonedds or inproc)");
}

std::string_view BackendName(Backend backend) {
  switch (backend) {
    case Backend::kFastDds: return "fastdds";
    case Backend::kCycloneDds: return "cyclonedds";
    case Backend::kInproc: return "inproc";
  }
  return "?";
}

TopicInfo EffectiveTopic(const TopicInfo& topic, bool reliable_all) {
  TopicInfo t = topic;
  if (!reliable_all) return t;
  t.qos.reliability = Reliability::kReliable;
  // A reader sees only what a writer sends after the reader has matched it; discovery is
  // asymmetric (a writer may match a reader before the reader matches the writer), so a volatile
  // reader could miss the first samples of a step-locked run. Transient-local hands them over.
  t.qos.durability = Durability::kTransientLocal;
  t.qos.history_depth = std::max(t.qos.history_depth, kLockstepDepth);
  t.qos.max_samples = std::max(t.qos.max_samples, t.qos.history_depth * t.qos.max_instances);
  return t;
}

BusOptions BusOptionsFromEnv(BusOptions base) {
  if (const char* v = Env("DATRI_DDS")) base.backend = ParseBackend(v);
  if (const char* v = Env("DATRI_DDS_DOMAIN")) {
    char* end = nullptr;
    const unsigned long d = std::strtoul(v, &end, 10);
    if (end == v || *end != '\0' || d > 232) {
      throw std::runtime_error(std::string("datri bus: DATRI_DDS_DOMAIN='") + v +
                               "' is not a domain id in 0..232");
    }
    base.domain_id = static_cast<uint32_t>(d);
  }
  if (const char* v = std::getenv("DATRI_DDS_INTERFACE")) base.interface = v;  // "" allowed
  if (const char* v = Env("DATRI_DDS_PEERS")) {
    base.peers.clear();
    std::string s(v);
    std::size_t start = 0;
    while (start <= s.size()) {
      const std::size_t comma = std::min(s.find(',', start), s.size());
      if (comma > start) base.peers.push_back(s.substr(start, comma - start));
      start = comma + 1;
    }
  }
  if (const char* v = Env("DATRI_DDS_PROFILE")) base.profile_file = v;
  if (const char* v = Env("DATRI_DDS_SECURITY")) {
    base.security.enabled = ParseSwitch("DATRI_DDS_SECURITY", v);
  }
  if (const char* v = Env("DATRI_DDS_SECURITY_DIR")) base.security.dir = v;
  return base;
}

bool IsLoopbackAddress(std::string_view address) { return address.starts_with("127."); }

std::vector<std::string> EffectivePeers(const BusOptions& options) {
  if (!options.peers.empty()) return options.peers;
  if (IsLoopbackAddress(options.interface)) return {"127.0.0.1"};
  return {};
}

}  // namespace datri::bus
