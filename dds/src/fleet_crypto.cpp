#include "fleet_crypto.hpp"

#include <openssl/bn.h>
#include <openssl/ec.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/x509v3.h>

#include <stdexcept>

#include "uavinspect/base/types.hpp"

namespace uavinspect::runtime::crypto {

namespace {

struct BioFree {
  void operator()(BIO* b) const { BIO_free_all(b); }
};
using Bio = std::unique_ptr<BIO, BioFree>;
struct StoreFree {
  void operator()(X509_STORE* s) const { X509_STORE_free(s); }
};
struct StoreCtxFree {
  void operator()(X509_STORE_CTX* s) const { X509_STORE_CTX_free(s); }
};
struct Pkcs7Free {
  void operator()(PKCS7* p) const { PKCS7_free(p); }
};

[[noreturn]] void fail(const std::string& what) {
  const std::string e = last_error();
  throw std::runtime_error(what + (e.empty() ? "" : " (" + e + ")"));
}

void check(int ok, const char* what) {
  if (ok != 1) fail(what);
}

std::string bio_text(BIO* b) {
  BUF_MEM* mem = nullptr;
  BIO_get_mem_ptr(b, &mem);
  return mem == nullptr ? std::string() : std::string(mem->data, mem->length);
}

Bio mem_bio() {
  Bio b(BIO_new(BIO_s_mem()));
  if (!b) fail("BIO_new");
  return b;
}

Bio file_bio(const std::filesystem::path& file, const char* what) {
  Bio b(BIO_new_file(file.c_str(), "r"));
  if (!b) {
    last_error();
    throw InputError(file.string() + ": expected a readable " + what);
  }
  return b;
}

void add_extension(X509* cert, X509V3_CTX* ctx, int nid, const char* value) {
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, ctx, nid, value);
  if (ext == nullptr) fail(std::string("X509V3_EXT_conf_nid ") + value);
  const int ok = X509_add_ext(cert, ext, -1);
  X509_EXTENSION_free(ext);
  check(ok, "X509_add_ext");
}

std::string time_text(const ASN1_TIME* t) {
  std::tm tm{};
  if (ASN1_TIME_to_tm(t, &tm) != 1) return "?";
  char buf[40];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buf;
}

std::unique_ptr<X509_STORE, StoreFree> store_with(X509* ca) {
  std::unique_ptr<X509_STORE, StoreFree> store(X509_STORE_new());
  if (!store) fail("X509_STORE_new");
  check(X509_STORE_add_cert(store.get(), ca), "X509_STORE_add_cert");
  return store;
}

}  // namespace

std::string last_error() {
  std::string out;
  while (const unsigned long e = ERR_get_error()) {
    char buf[256];
    ERR_error_string_n(e, buf, sizeof buf);
    out = buf;  // the newest is the most specific
  }
  return out;
}

Key new_ec_key() {
  Key k(EVP_EC_gen("P-256"));
  if (!k) fail("EC P-256 key generation");
  return k;
}

std::string key_pem(EVP_PKEY* key) {
  Bio b = mem_bio();
  check(PEM_write_bio_PrivateKey(b.get(), key, nullptr, nullptr, 0, nullptr, nullptr),
        "PEM_write_bio_PrivateKey");
  return bio_text(b.get());
}

std::string cert_pem(X509* cert) {
  Bio b = mem_bio();
  check(PEM_write_bio_X509(b.get(), cert), "PEM_write_bio_X509");
  return bio_text(b.get());
}

Cert read_cert(const std::filesystem::path& file) {
  Bio b = file_bio(file, "PEM certificate");
  Cert c(PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr));
  if (!c) {
    throw InputError(file.string() + ": expected a PEM certificate (" + last_error() + ")");
  }
  return c;
}

Key read_key(const std::filesystem::path& file) {
  Bio b = file_bio(file, "PEM private key");
  Key k(PEM_read_bio_PrivateKey(b.get(), nullptr, nullptr, nullptr));
  if (!k) {
    throw InputError(file.string() + ": expected an unencrypted PEM private key (" + last_error() +
                     ")");
  }
  return k;
}

Cert make_certificate(const std::string& cn, EVP_PKEY* key, X509* issuer, EVP_PKEY* issuer_key,
                      Validity validity, bool ca) {
  Cert c(X509_new());
  if (!c) fail("X509_new");
  check(X509_set_version(c.get(), 2), "X509_set_version");
  // A random 127-bit serial: certificates of a re-made fleet never repeat one.
  BIGNUM* serial = BN_new();
  if (serial == nullptr || BN_rand(serial, 127, BN_RAND_TOP_ANY, BN_RAND_BOTTOM_ANY) != 1 ||
      BN_to_ASN1_INTEGER(serial, X509_get_serialNumber(c.get())) == nullptr) {
    BN_free(serial);
    fail("certificate serial");
  }
  BN_free(serial);
  if (ASN1_TIME_set(X509_getm_notBefore(c.get()), validity.from) == nullptr ||
      ASN1_TIME_set(X509_getm_notAfter(c.get()), validity.to) == nullptr) {
    fail("certificate validity");
  }
  check(X509_set_pubkey(c.get(), key), "X509_set_pubkey");
  X509_NAME* name = X509_get_subject_name(c.get());
  const auto* o = reinterpret_cast<const unsigned char*>("uavinspect");
  const auto* n = reinterpret_cast<const unsigned char*>(cn.c_str());
  check(X509_NAME_add_entry_by_txt(name, "O", MBSTRING_ASC, o, -1, -1, 0), "subject O");
  check(X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_ASC, n, -1, -1, 0), "subject CN");
  X509* signer = issuer != nullptr ? issuer : c.get();
  check(X509_set_issuer_name(c.get(), X509_get_subject_name(signer)), "X509_set_issuer_name");
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, signer, c.get(), nullptr, nullptr, 0);
  add_extension(c.get(), &ctx, NID_basic_constraints,
                ca ? "critical,CA:TRUE" : "critical,CA:FALSE");
  add_extension(c.get(), &ctx, NID_key_usage,
                ca ? "critical,digitalSignature,keyCertSign,cRLSign" : "critical,digitalSignature");
  add_extension(c.get(), &ctx, NID_subject_key_identifier, "hash");
  if (X509_sign(c.get(), issuer_key, EVP_sha256()) <= 0) fail("X509_sign");
  return c;
}

namespace {
std::string name_rfc2253(const X509_NAME* name) {
  Bio b = mem_bio();
  if (X509_NAME_print_ex(b.get(), name, 0, XN_FLAG_RFC2253) < 0) fail("X509_NAME_print_ex");
  return bio_text(b.get());
}
}  // namespace

std::string subject_rfc2253(X509* cert) { return name_rfc2253(X509_get_subject_name(cert)); }
std::string issuer_rfc2253(X509* cert) { return name_rfc2253(X509_get_issuer_name(cert)); }

std::string not_after_text(X509* cert) { return time_text(X509_get0_notAfter(cert)); }
std::string not_before_text(X509* cert) { return time_text(X509_get0_notBefore(cert)); }

std::string smime_sign(const std::string& text, X509* ca, EVP_PKEY* ca_key) {
  // As `openssl smime -sign -text`: the signed content is the text with a text/plain MIME
  // header, the signature detached; Fast DDS verifies with PKCS7_TEXT.
  const int flags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  Bio in(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
  if (!in) fail("BIO_new_mem_buf");
  std::unique_ptr<PKCS7, Pkcs7Free> p7(PKCS7_sign(ca, ca_key, nullptr, in.get(), flags));
  if (!p7) fail("PKCS7_sign");
  Bio out = mem_bio();
  check(SMIME_write_PKCS7(out.get(), p7.get(), in.get(), flags), "SMIME_write_PKCS7");
  return bio_text(out.get());
}

std::string smime_verified_text(const std::filesystem::path& file, X509* ca) {
  Bio in = file_bio(file, "S/MIME signed document");
  BIO* content = nullptr;
  std::unique_ptr<PKCS7, Pkcs7Free> p7(SMIME_read_PKCS7(in.get(), &content));
  Bio data(content);
  if (!p7) {
    throw InputError(file.string() + ": expected an S/MIME signed document (" + last_error() + ")");
  }
  auto store = store_with(ca);
  // The CA signs these documents at any time; their own validity is checked by the caller.
  X509_STORE_set_flags(store.get(), X509_V_FLAG_NO_CHECK_TIME);
  Bio out = mem_bio();
  if (PKCS7_verify(p7.get(), nullptr, store.get(), data.get(), out.get(), PKCS7_TEXT) != 1) {
    throw InputError(file.string() + ": signature does not verify against the fleet CA (" +
                     last_error() + "): expected a document signed by this fleet's ca.pem");
  }
  return bio_text(out.get());
}

std::string verify_certificate(X509* cert, X509* ca, std::time_t now) {
  auto store = store_with(ca);
  std::unique_ptr<X509_STORE_CTX, StoreCtxFree> ctx(X509_STORE_CTX_new());
  if (!ctx) fail("X509_STORE_CTX_new");
  check(X509_STORE_CTX_init(ctx.get(), store.get(), cert, nullptr), "X509_STORE_CTX_init");
  X509_STORE_CTX_set_time(ctx.get(), 0, now);
  if (X509_verify_cert(ctx.get()) == 1) return "";
  const int err = X509_STORE_CTX_get_error(ctx.get());
  last_error();
  return X509_verify_cert_error_string(err);
}

bool key_matches(X509* cert, EVP_PKEY* key) {
  const bool ok = X509_check_private_key(cert, key) == 1;
  last_error();
  return ok;
}

}  // namespace uavinspect::runtime::crypto
