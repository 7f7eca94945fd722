// DDS Security with the builtin plugins (PKI-DH, Access-Permissions, AES-GCM-GMAC), on the
// certificates, governance and permissions of deploy/security/make-certs.sh.
//
// Every participant is a process of its own (datri_security_peer), so every sample crosses the
// wire and no vendor's in-process delivery can stand in for it. One run per vendor pair, on a
// domain of its own, with seven participants on datri/target_state at once:
//   genuine  secured as `target` (may publish it)        writes tag 1
//   reader   secured as `estimator` (may subscribe it)   counts what it receives
//   plain    unsecured writer                            writes tag 2
//   eaves    unsecured reader                            counts what it receives
//   agent    secured as `agent_0` (may not publish it)   tries to write tag 3
//   forged   agent_0's certificate with target's permissions   tries to write tag 4
//   foreign  a complete identity `target` of another CA  writes tag 5
// The writers use the first vendor of the pair, the readers the second.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <ostream>
#include <sstream>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "idl/bus.h"

extern char** environ;

namespace datri::bus::testing {
namespace {

namespace fs = std::filesystem;
using std::chrono::milliseconds;
using std::chrono::steady_clock;

constexpr uint32_t kFirstDomain = 56;  // 56, 57: one per vendor, unique to this binary
constexpr uint32_t kGenuine = 1, kPlain = 2, kAgent = 3, kForged = 4, kForeign = 5;
// Readers outlast writers, which start after them: every writer's samples have a reader.
constexpr double kReaderS = 12.0;
constexpr double kWriterS = 9.0;

// What one peer said (see security_peer.cc) and its exit status.
struct PeerResult {
  int rc = -1;
  std::string output;
  std::map<uint32_t, int> tags;  // sub: samples received per tag
  int published = 0;
  int matched = -1;

  int Count(uint32_t tag) const {
    auto it = tags.find(tag);
    return it == tags.end() ? 0 : it->second;
  }
  bool Says(const std::string& text) const { return output.find(text) != std::string::npos; }
};

PeerResult ParsePeerOutput(int rc, const std::string& output) {
  PeerResult r;
  r.rc = rc;
  r.output = output;
  std::istringstream in(output);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "tag") {
      uint32_t tag = 0;
      int count = 0;
      words >> tag >> count;
      r.tags[tag] = count;
    } else if (word == "published") {
      words >> r.published;
    } else if (word == "matched") {
      words >> r.matched;
    }
  }
  return r;
}

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class Peer {
 public:
  Peer(const std::vector<std::string>& args, const fs::path& out) : out_(out) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    if (posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
  }

  // Waits until `deadline` (then kills it) and returns what it said.
  PeerResult Finish(steady_clock::time_point deadline) {
    int rc = -1;
    int status = 0;
    while (pid_ > 0) {
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        break;
      }
      if (steady_clock::now() > deadline) {
        kill(pid_, SIGKILL);
        waitpid(pid_, &status, 0);
        break;
      }
      std::this_thread::sleep_for(milliseconds(20));
    }
    pid_ = -1;
    return ParsePeerOutput(rc, ReadFile(out_));
  }

 private:
  pid_t pid_ = -1;
  fs::path out_;
};

void Copy(const fs::path& from, const fs::path& to) {
  fs::copy_file(from, to, fs::copy_options::overwrite_existing);
}

// Certificates of this test, made once per process into a temporary folder.
class Certs {
 public:
  static const Certs& Get() {
    if (instance_ == nullptr) instance_ = new Certs();
    return *instance_;
  }
  // Null until Get() made them.
  static const Certs* Made() { return instance_; }
  fs::path root;   // removed at the end of the test program
  fs::path ours;   // make-certs.sh output, plus the identity `forged`
  fs::path other;  // make-certs.sh output of another CA
  std::string error;

 private:
  Certs() {
    char tmpl[] = "/tmp/datri_security_test_XXXXXX";
    const char* root = mkdtemp(tmpl);
    if (root == nullptr) {
      error = "mkdtemp failed";
      return;
    }
    this->root = root;
    ours = this->root / "ours";
    other = this->root / "other";
    for (const fs::path& dir : {ours, other}) {
      const std::string cmd = std::string(DATRI_MAKE_CERTS) + " " + dir.string() +
                              " --agents 1 --days 2 >" + dir.string() + ".log 2>&1";
      if (std::system(cmd.c_str()) != 0) {
        error = "make-certs.sh failed: " + ReadFile(dir.string() + ".log");
        return;
      }
    }
    // agent_0's own certificate and key with the target's (validly signed) permissions.
    fs::create_directories(ours / "forged");
    Copy(ours / "agent_0" / "cert.pem", ours / "forged" / "cert.pem");
    Copy(ours / "agent_0" / "key.pem", ours / "forged" / "key.pem");
    Copy(ours / "target" / "permissions.p7s", ours / "forged" / "permissions.p7s");
  }

  static inline Certs* instance_ = nullptr;
};

struct VendorPair {
  std::string writers;
  std::string readers;
  uint32_t domain;
};

void PrintTo(const VendorPair& vp, std::ostream* os) {
  *os << vp.writers << " writers, " << vp.readers << " readers, domain " << vp.domain;
}

struct RunResult {
  PeerResult genuine, reader, plain, eaves, agent, forged, foreign;
};

RunResult RunPeers(const VendorPair& vp) {
  const Certs& c = Certs::Get();
  const std::string domain = std::to_string(vp.domain);
  const fs::path logs = c.ours.parent_path() / ("run_" + domain);
  fs::create_directories(logs);
  auto sub = [&](const std::string& name, const std::string& dir, const std::string& identity) {
    return Peer({DATRI_SECURITY_PEER, "sub", vp.readers, domain, dir, identity,
                 std::to_string(kReaderS)},
                logs / (name + ".out"));
  };
  auto pub = [&](const std::string& name, const std::string& dir, const std::string& identity,
                 uint32_t tag) {
    return Peer({DATRI_SECURITY_PEER, "pub", vp.writers, domain, dir, identity,
                 std::to_string(kWriterS), std::to_string(tag)},
                logs / (name + ".out"));
  };
  Peer reader = sub("reader", c.ours, "estimator");
  Peer eaves = sub("eaves", "-", "eaves");
  Peer genuine = pub("genuine", c.ours, "target", kGenuine);
  Peer plain = pub("plain", "-", "plain", kPlain);
  Peer agent = pub("agent", c.ours, "agent_0", kAgent);
  Peer forged = pub("forged", c.ours, "forged", kForged);
  Peer foreign = pub("foreign", c.other, "target", kForeign);
  const auto deadline = steady_clock::now() + milliseconds(static_cast<int>((kReaderS + 20) * 1000));
  RunResult r;
  r.genuine = genuine.Finish(deadline);
  r.plain = plain.Finish(deadline);
  r.agent = agent.Finish(deadline);
  r.forged = forged.Finish(deadline);
  r.foreign = foreign.Finish(deadline);
  r.reader = reader.Finish(deadline);
  r.eaves = eaves.Finish(deadline);
  return r;
}

// One run per vendor pair, shared by that pair's tests.
const RunResult& ResultOf(const VendorPair& vp) {
  static std::map<uint32_t, RunResult> runs;
  auto it = runs.find(vp.domain);
  if (it == runs.end()) it = runs.emplace(vp.domain, RunPeers(vp)).first;
  return it->second;
}

class RemoveCerts : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ignored;
    if (Certs::Made() != nullptr && !Certs::Made()->root.empty())
      fs::remove_all(Certs::Made()->root, ignored);
  }
};
const ::testing::Environment* const kRemoveCerts =
    ::testing::AddGlobalTestEnvironment(new RemoveCerts);

class Security : public ::testing::TestWithParam<VendorPair> {
 protected:
  void SetUp() override {
    ASSERT_EQ(Certs::Get().error, "");
    result_ = &ResultOf(GetParam());
  }
  const RunResult& r() const { return *result_; }

 private:
  const RunResult* result_ = nullptr;
};

TEST_P(Security, SecuredReaderGetsTheGenuineWriterAndNoOneElse) {
  ASSERT_EQ(r().genuine.rc, 0) << r().genuine.output;
  ASSERT_EQ(r().reader.rc, 0) << r().reader.output;
  EXPECT_GT(r().genuine.published, 0);
  // Most of what the genuine writer wrote, all but the handshake's first samples.
  EXPECT_GT(r().reader.Count(kGenuine), r().genuine.published / 2) << r().reader.output;
  for (uint32_t tag : {kPlain, kAgent, kForged, kForeign}) {
    EXPECT_EQ(r().reader.Count(tag), 0) << "tag " << tag << " got through:\n" << r().reader.output;
  }
  EXPECT_EQ(r().reader.matched, 1) << "matched writers other than the genuine one";
  EXPECT_EQ(r().genuine.matched, 1) << "matched readers other than the secured one";
}

TEST_P(Security, UnsecuredReaderReadsNothingOfTheSecuredWriter) {
  ASSERT_EQ(r().eaves.rc, 0) << r().eaves.output;
  EXPECT_EQ(r().eaves.Count(kGenuine), 0) << r().eaves.output;
  // Not blind: it does read the unsecured writer beside it.
  EXPECT_GT(r().eaves.Count(kPlain), 0) << r().eaves.output;
}

TEST_P(Security, UnsecuredWriterInjectsNothing) {
  ASSERT_EQ(r().plain.rc, 0) << r().plain.output;
  EXPECT_GT(r().plain.published, 0);
  EXPECT_EQ(r().reader.Count(kPlain), 0) << r().reader.output;
  EXPECT_EQ(r().plain.matched, 1) << "the unsecured writer should match the unsecured reader only";
}

TEST_P(Security, AgentCertificateMayNotWriteTargetState) {
  // Access control refuses the writer where it is made; nothing of it arrives either way.
  EXPECT_EQ(r().agent.rc, 3) << r().agent.output;
  EXPECT_TRUE(r().agent.Says("writer refused")) << r().agent.output;
  EXPECT_EQ(r().reader.Count(kAgent), 0) << r().reader.output;
}

TEST_P(Security, AnotherIdentitysPermissionsAreRefused) {
  // The target's permissions name the target's subject, not agent_0's.
  EXPECT_EQ(r().forged.rc, 4) << r().forged.output;
  EXPECT_TRUE(r().forged.Says("participant refused")) << r().forged.output;
  EXPECT_EQ(r().reader.Count(kForged), 0) << r().reader.output;
}

TEST_P(Security, IdentityOfAnotherCaTalksToNoOne) {
  ASSERT_EQ(r().foreign.rc, 0) << r().foreign.output;
  EXPECT_GT(r().foreign.published, 0);
  EXPECT_EQ(r().foreign.matched, 0) << r().foreign.output;
  EXPECT_EQ(r().reader.Count(kForeign), 0) << r().reader.output;
  EXPECT_EQ(r().eaves.Count(kForeign), 0) << r().eaves.output;
}

TEST(SecurityOptions, FromTheEnvironment) {
  setenv("DATRI_DDS_SECURITY", "on", 1);
  setenv("DATRI_DDS_SECURITY_DIR", "/x/certs", 1);
  BusOptions o = BusOptionsFromEnv();
  EXPECT_TRUE(o.security.enabled);
  EXPECT_EQ(o.security.dir, "/x/certs");
  EXPECT_EQ(o.security.identity, "");  // each process names its own
  setenv("DATRI_DDS_SECURITY", "OFF", 1);
  BusOptions base;
  base.security = {true, "/y", "target"};
  o = BusOptionsFromEnv(base);
  EXPECT_FALSE(o.security.enabled);
  EXPECT_EQ(o.security.dir, "/x/certs");
  EXPECT_EQ(o.security.identity, "target");
  setenv("DATRI_DDS_SECURITY", "maybe", 1);
  EXPECT_THROW(BusOptionsFromEnv(), std::runtime_error);
  unsetenv("DATRI_DDS_SECURITY");
  unsetenv("DATRI_DDS_SECURITY_DIR");
  EXPECT_FALSE(BusOptionsFromEnv().security.enabled);
}

std::string ResolveError(const SecurityOptions& s) {
  try {
    ResolveSecurityFiles(s);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(SecurityOptions, FilesOfTheScriptsLayoutOrTheMissingOneNamed) {
  const Certs& c = Certs::Get();
  ASSERT_EQ(c.error, "");
  const SecurityFiles f = ResolveSecurityFiles({true, c.ours.string(), "agent_0"});
  EXPECT_EQ(f.identity_ca, (c.ours / "ca.pem").string());
  EXPECT_EQ(f.permissions_ca, f.identity_ca);
  EXPECT_EQ(f.governance, (c.ours / "governance.p7s").string());
  EXPECT_EQ(f.certificate, (c.ours / "agent_0" / "cert.pem").string());
  EXPECT_EQ(f.private_key, (c.ours / "agent_0" / "key.pem").string());
  EXPECT_EQ(f.permissions, (c.ours / "agent_0" / "permissions.p7s").string());
  EXPECT_NE(ResolveError({true, c.ours.string(), "agent_7"})
                .find("certificate of agent_7 '" + (c.ours / "agent_7" / "cert.pem").string() +
                      "' not found"),
            std::string::npos)
      << ResolveError({true, c.ours.string(), "agent_7"});
  EXPECT_NE(ResolveError({true, "", "target"}).find("no folder"), std::string::npos);
  EXPECT_NE(ResolveError({true, c.ours.string(), ""}).find("no identity"), std::string::npos);
}

TEST(SecurityOptions, InprocRefusesSecurity) {
  BusOptions o;
  o.backend = Backend::kInproc;
  o.security = {true, "/x", "target"};
  EXPECT_THROW(MakeBus(o), std::runtime_error);
}

std::string PairName(const ::testing::TestParamInfo<VendorPair>& info) {
  return info.param.writers + "_to_" + info.param.readers;
}

std::vector<VendorPair> BuiltPairs() {
  std::vector<VendorPair> pairs;
#ifdef DATRI_TEST_FASTDDS
  pairs.push_back({"fastdds", "fastdds", kFirstDomain});
#endif
#ifdef DATRI_TEST_CYCLONEDDS
  pairs.push_back({"cyclonedds", "cyclonedds", kFirstDomain + 1});
#endif
  return pairs;
}

INSTANTIATE_TEST_SUITE_P(Vendors, Security, ::testing::ValuesIn(BuiltPairs()), PairName);

}  // namespace
}  // namespace datri::bus::testing
