#include "services/dds/security.hpp"

#include "services/common/error.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <cstdlib>
#include <memory>

namespace swarmtwin::dds {

namespace fs = std::filesystem;

namespace {

template <typename T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using X509Ptr = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;

[[noreturn]] void Invalid(const fs::path& file, const std::string& why) {
  throw Error(ErrorCode::kInvalidArgument, "DDS Security file " + file.string() + ": " + why);
}

// The newest OpenSSL error, as text (and the queue cleared).
std::string OpenSslError() {
  const unsigned long code = ERR_get_error();
  ERR_clear_error();
  if (code == 0) return "no detail from OpenSSL";
  char text[256];
  ERR_error_string_n(code, text, sizeof text);
  return text;
}

Bio OpenFile(const fs::path& file) {
  if (!fs::is_regular_file(file)) {
    throw Error(ErrorCode::kNotFound,
                "DDS Security file " + file.string() + " does not exist (make a PKI with scripts/make-pki)");
  }
  Bio bio(BIO_new_file(file.c_str(), "r"));
  if (!bio) Invalid(file, "cannot be read: " + OpenSslError());
  return bio;
}

X509Ptr ReadCertificate(const fs::path& file) {
  Bio bio = OpenFile(file);
  X509Ptr cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) Invalid(file, "is not a PEM certificate: " + OpenSslError());
  return cert;
}

Store StoreOf(const fs::path& ca_file) {
  X509Ptr ca = ReadCertificate(ca_file);
  Store store(X509_STORE_new());
  if (!store || X509_STORE_add_cert(store.get(), ca.get()) != 1) {
    Invalid(ca_file, "cannot be used as a CA: " + OpenSslError());
  }
  return store;
}

void VerifyCertificate(const fs::path& cert_file, const fs::path& ca_file) {
  X509Ptr cert = ReadCertificate(cert_file);
  Store store = StoreOf(ca_file);
  StoreCtx ctx(X509_STORE_CTX_new());
  if (!ctx || X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr) != 1) {
    Invalid(cert_file, "cannot be verified: " + OpenSslError());
  }
  if (X509_verify_cert(ctx.get()) != 1) {
    const int error = X509_STORE_CTX_get_error(ctx.get());
    Invalid(cert_file, std::string("does not verify against the identity CA ") + ca_file.string() +
                           ": " + X509_verify_cert_error_string(error));
  }
}

void VerifyKeyMatches(const fs::path& key_file, const fs::path& cert_file) {
  Bio bio = OpenFile(key_file);
  Key key(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
  if (!key) Invalid(key_file, "is not a PEM private key (without a password): " + OpenSslError());
  X509Ptr cert = ReadCertificate(cert_file);
  if (X509_check_private_key(cert.get(), key.get()) != 1) {
    ERR_clear_error();
    Invalid(key_file, "is not the private key of the certificate " + cert_file.string());
  }
}

void VerifySigned(const fs::path& file, const fs::path& ca_file) {
  Bio bio = OpenFile(file);
  BIO* content = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(bio.get(), &content));
  Bio content_owner(content);
  if (!p7) Invalid(file, "is not an S/MIME signed document (openssl smime -sign): " + OpenSslError());
  Store store = StoreOf(ca_file);
  Bio out(BIO_new(BIO_s_null()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1) {
    Invalid(file, "its signature does not verify against the permissions CA " + ca_file.string() +
                      " (tampered, or signed by another CA): " + OpenSslError());
  }
}

std::string FileUri(const fs::path& file) { return "file://" + fs::absolute(file).string(); }

}  // namespace

SecurityFiles SecurityFiles::InPki(const fs::path& dir, const std::string& identity) {
  return SecurityFiles{
      .identity_ca = dir / "identity_ca.pem",
      .certificate = dir / identity / "cert.pem",
      .private_key = dir / identity / "key.pem",
      .permissions_ca = dir / "permissions_ca.pem",
      .governance = dir / "governance.p7s",
      .permissions = dir / identity / "permissions.p7s",
  };
}

std::optional<fs::path> SecurityDir(const std::string& flag) {
  if (!flag.empty()) return fs::path(flag);
  if (const char* env = std::getenv("SWARMTWIN_SECURITY_DIR"); env != nullptr && *env != '\0') {
    return fs::path(env);
  }
  return std::nullopt;
}

std::string SecurityIdentity(const std::string& given) {
  if (!given.empty()) return given;
  if (const char* env = std::getenv("SWARMTWIN_SECURITY_IDENTITY"); env != nullptr && *env != '\0') {
    return env;
  }
  throw Error(ErrorCode::kInvalidArgument,
              "DDS Security is on but this program has no identity: set SWARMTWIN_SECURITY_IDENTITY "
              "to one of the PKI's participants (twin, robot-N, operator-K, monitor-K)");
}

void VerifySecurityFiles(const SecurityFiles& files) {
  VerifyCertificate(files.certificate, files.identity_ca);
  VerifyKeyMatches(files.private_key, files.certificate);
  VerifySigned(files.governance, files.permissions_ca);
  VerifySigned(files.permissions, files.permissions_ca);
}

void ApplySecurity(const SecurityFiles& files, eprosima::fastdds::dds::DomainParticipantQos& qos) {
  auto& properties = qos.properties().properties();
  auto set = [&](const std::string& name, const std::string& value) {
    properties.emplace_back(name, value);
  };
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", FileUri(files.identity_ca));
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", FileUri(files.certificate));
  set("dds.sec.auth.builtin.PKI-DH.private_key", FileUri(files.private_key));
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca", FileUri(files.permissions_ca));
  set("dds.sec.access.builtin.Access-Permissions.governance", FileUri(files.governance));
  set("dds.sec.access.builtin.Access-Permissions.permissions", FileUri(files.permissions));
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace swarmtwin::dds
