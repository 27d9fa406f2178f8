#include "tasksync/distributed/security.hpp"

#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <memory>

#include "tasksync/scenario/config_node.hpp"

namespace tasksync {
namespace {

struct OpenSslFree {
  void operator()(BIO* p) const { BIO_free(p); }
  void operator()(X509* p) const { X509_free(p); }
  void operator()(X509_STORE* p) const { X509_STORE_free(p); }
  void operator()(X509_STORE_CTX* p) const { X509_STORE_CTX_free(p); }
  void operator()(EVP_PKEY* p) const { EVP_PKEY_free(p); }
  void operator()(PKCS7* p) const { PKCS7_free(p); }
};
template <class T>
using Owned = std::unique_ptr<T, OpenSslFree>;

/// OpenSSL's reasons for the last failure, oldest first (and its error queue emptied).
std::string openssl_reasons() {
  std::string out;
  for (unsigned long e; (e = ERR_get_error()) != 0;) {
    const char* reason = ERR_reason_error_string(e);
    out += (out.empty() ? "" : ", ") + std::string(reason ? reason : "unknown error");
  }
  return out.empty() ? "no reason given" : out;
}

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& what) {
  throw ConfigError(file.string() + ": " + what);
}

/// An absolute path to a file that exists and can be read.
std::filesystem::path readable(const std::filesystem::path& file) {
  if (!std::ifstream(file)) {
    fail(file, std::string("cannot read it (") + std::strerror(errno) +
                   "): make the material with deploy/security/generate.sh (docs/security.md)");
  }
  return std::filesystem::absolute(file);
}

Owned<BIO> open(const std::filesystem::path& file) {
  Owned<BIO> bio(BIO_new_file(file.c_str(), "r"));
  if (!bio) fail(file, "cannot open it: " + openssl_reasons());
  return bio;
}

Owned<X509> read_certificate(const std::filesystem::path& file) {
  Owned<X509> cert(PEM_read_bio_X509(open(file).get(), nullptr, nullptr, nullptr));
  if (!cert) fail(file, "expected a PEM certificate: " + openssl_reasons());
  return cert;
}

Owned<X509_STORE> trusting(const X509* ca) {
  Owned<X509_STORE> store(X509_STORE_new());
  if (!store || X509_STORE_add_cert(store.get(), const_cast<X509*>(ca)) != 1) {
    throw std::runtime_error("OpenSSL: cannot build a trust store: " + openssl_reasons());
  }
  return store;
}

/// `cert` was issued by the CA in `store` and is valid now.
void check_issued(const std::filesystem::path& cert_file, X509* cert, X509_STORE* store,
                  const std::filesystem::path& ca_file) {
  Owned<X509_STORE_CTX> context(X509_STORE_CTX_new());
  if (!context || X509_STORE_CTX_init(context.get(), store, cert, nullptr) != 1) {
    throw std::runtime_error("OpenSSL: cannot verify a certificate: " + openssl_reasons());
  }
  if (X509_verify_cert(context.get()) != 1) {
    fail(cert_file, std::string("not accepted by the identity CA ") + ca_file.string() + ": " +
                        X509_verify_cert_error_string(X509_STORE_CTX_get_error(context.get())));
  }
}

/// `file` is an S/MIME document signed by the CA in `store`, unchanged since.
void check_signed(const std::filesystem::path& file, X509_STORE* store, const std::filesystem::path& ca_file) {
  BIO* content_raw = nullptr;
  Owned<PKCS7> document(SMIME_read_PKCS7(open(file).get(), &content_raw));
  Owned<BIO> content(content_raw);
  if (!document) fail(file, "expected an S/MIME signed document (openssl smime -sign): " + openssl_reasons());
  if (PKCS7_verify(document.get(), nullptr, store, content.get(), nullptr, PKCS7_TEXT) != 1) {
    fail(file, "its signature does not verify against the permissions CA " + ca_file.string() +
                   " (the document was changed after signing, or another CA signed it): " + openssl_reasons());
  }
}

}  // namespace

std::string agent_identity(int id) { return "agent-" + std::to_string(id); }

transport::DdsSecurity security_files(const std::filesystem::path& dir, const std::string& identity) {
  transport::DdsSecurity s;
  s.identity_ca = readable(dir / "identity_ca.pem");
  s.identity_certificate = readable(dir / identity / "cert.pem");
  s.private_key = readable(dir / identity / "key.pem");
  s.permissions_ca = readable(dir / "permissions_ca.pem");
  s.governance = readable(dir / "governance.p7s");
  s.permissions = readable(dir / "permissions.p7s");

  const Owned<X509> identity_ca = read_certificate(s.identity_ca);
  const Owned<X509> certificate = read_certificate(s.identity_certificate);
  check_issued(s.identity_certificate, certificate.get(), trusting(identity_ca.get()).get(), s.identity_ca);
  const Owned<EVP_PKEY> key(PEM_read_bio_PrivateKey(open(s.private_key).get(), nullptr, nullptr, nullptr));
  if (!key) fail(s.private_key, "expected an unencrypted PEM private key: " + openssl_reasons());
  if (X509_check_private_key(certificate.get(), key.get()) != 1) {
    ERR_clear_error();
    fail(s.private_key, "is not the key of " + s.identity_certificate);
  }

  const Owned<X509> permissions_ca = read_certificate(s.permissions_ca);
  const Owned<X509_STORE> permissions_trust = trusting(permissions_ca.get());
  check_signed(s.governance, permissions_trust.get(), s.permissions_ca);
  check_signed(s.permissions, permissions_trust.get(), s.permissions_ca);
  return s;
}

transport::DdsOptions with_security(transport::DdsOptions options, const Scenario& scenario,
                                    const std::string& identity) {
  if (!scenario.security_dir.empty()) options.security = security_files(scenario.security_dir, identity);
  return options;
}

void check_security_material(const Scenario& scenario) {
  if (scenario.security_dir.empty()) return;
  security_files(scenario.security_dir, kCoordinatorIdentity);
  for (const AgentSpec& agent : scenario.agents) security_files(scenario.security_dir, agent_identity(agent.id));
}

}  // namespace tasksync
