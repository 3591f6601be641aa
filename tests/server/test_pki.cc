#include "test_pki.h"

#include <sys/stat.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace lipcart::server::testing {

namespace fs = std::filesystem;

namespace {

// `openssl ca` is the openssl 3.0 command that takes explicit -startdate/-enddate, which is
// how the expired certificates get a validity period in the past without a fake clock.
constexpr const char* kScript = R"(set -e
cat > ca.cnf <<'CNF'
[ ca ]
default_ca = ca_default
[ ca_default ]
database = index.txt
serial = serial
new_certs_dir = .
default_md = sha256
policy = policy_any
copy_extensions = copy
unique_subject = no
[ policy_any ]
commonName = supplied
CNF
: > index.txt
echo 1000 > serial
ca() {
  openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -days 2 \
    -subj "/CN=$1" -keyout "$1.key" -out "$1.pem"
}
leaf() {  # NAME CA SAN START END
  openssl req -new -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -subj "/CN=$1" \
    -addext "subjectAltName=$3" -keyout "$1.key" -out "$1.csr"
  openssl ca -batch -notext -config ca.cnf -cert "$2.pem" -keyfile "$2.key" -in "$1.csr" \
    -out "$1.pem" -startdate "$4" -enddate "$5"
}
from=$(date -u -d '-1 hour' +%Y%m%d%H%M%SZ)
until=$(date -u -d '+1 day' +%Y%m%d%H%M%SZ)
ca server-ca
ca client-ca
ca other-ca
leaf server server-ca "DNS:localhost,IP:127.0.0.1" "$from" "$until"
leaf expired-server server-ca "DNS:localhost,IP:127.0.0.1" 20200101000000Z 20200102000000Z
leaf client client-ca "DNS:lipcart-test-client" "$from" "$until"
leaf expired-client client-ca "DNS:lipcart-test-client" 20200101000000Z 20200102000000Z
leaf other-client other-ca "DNS:lipcart-test-client" "$from" "$until"
)";

}  // namespace

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TestPki::TestPki() {
  char tmpl[] = "/tmp/lipcart-pki-XXXXXX";
  if (mkdtemp(tmpl) == nullptr) {
    error_ = "cannot create a temporary directory";
    return;
  }
  dir_ = tmpl;
  const fs::path script = WriteFile("make.sh", kScript);
  const std::string command =
      "cd " + dir_.string() + " && bash " + script.string() + " >openssl.log 2>&1";
  const int status = std::system(command.c_str());
  if (status != 0) {
    error_ = "openssl (installed by deploy/install-deps.sh) failed with status " +
             std::to_string(status) + ":\n" + ReadText(dir_ / "openssl.log");
    return;
  }
  for (const char* name : {"server-ca", "server", "expired-server", "client-ca", "client",
                           "expired-client", "other-ca", "other-client"}) {
    if (!fs::exists(cert(name)) || !fs::exists(key(name))) {
      error_ =
          std::string("openssl made no ") + name + ".pem/.key:\n" + ReadText(dir_ / "openssl.log");
      return;
    }
  }
}

TestPki::~TestPki() {
  std::error_code ec;
  if (!dir_.empty()) fs::remove_all(dir_, ec);
}

std::string TestPki::CertPem(const std::string& name) const { return ReadText(cert(name)); }
std::string TestPki::KeyPem(const std::string& name) const { return ReadText(key(name)); }

fs::path TestPki::WriteFile(const std::string& name, const std::string& text, unsigned mode) const {
  const fs::path path = dir_ / name;
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << text;
  }
  ::chmod(path.c_str(), static_cast<mode_t>(mode));
  return path;
}

}  // namespace lipcart::server::testing
