#pragma once
// The OpenSSL (libcrypto) pieces of the fleet directory (security.cpp, keys.cpp): owning handles,
// EC P-256 keys, X.509 certificates, S/MIME signatures as DDS Security expects them (detached,
// text, signed by the CA, like `openssl smime -sign -text`). Not installed: internal to dds/.
#include <openssl/evp.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>

#include <ctime>
#include <filesystem>
#include <memory>
#include <string>

namespace uavinspect::runtime::crypto {

struct KeyFree {
  void operator()(EVP_PKEY* k) const { EVP_PKEY_free(k); }
};
struct CertFree {
  void operator()(X509* c) const { X509_free(c); }
};
using Key = std::unique_ptr<EVP_PKEY, KeyFree>;
using Cert = std::unique_ptr<X509, CertFree>;

/// The newest OpenSSL error text (empty when none), and clears the queue.
std::string last_error();

/// A new EC key on P-256 (the curve DDS Security's builtin PKI-DH signs with).
Key new_ec_key();
/// PEM texts (the key unencrypted, PKCS#8).
std::string key_pem(EVP_PKEY* key);
std::string cert_pem(X509* cert);
/// Reads a PEM certificate or private key; throws InputError naming the file.
Cert read_cert(const std::filesystem::path& file);
Key read_key(const std::filesystem::path& file);

/// Validity window [from, to] (seconds since the Unix epoch).
struct Validity {
  std::time_t from = 0, to = 0;
};
/// A certificate with subject "CN=<cn>,O=uavinspect" for `key`, signed by `issuer_key` (SHA-256);
/// `issuer` null: self-signed. `ca`: basic constraints CA:TRUE and the key usages of a CA
/// (certificate and CRL signing, and digital signature for the S/MIME documents).
Cert make_certificate(const std::string& cn, EVP_PKEY* key, X509* issuer, EVP_PKEY* issuer_key,
                      Validity validity, bool ca);
/// The subject as an RFC 2253 string ("CN=uav-0,O=uavinspect"), as DDS Security compares it.
std::string subject_rfc2253(X509* cert);
std::string issuer_rfc2253(X509* cert);
/// Not-after of a certificate, as "YYYY-MM-DD HH:MM:SS UTC".
std::string not_after_text(X509* cert);
std::string not_before_text(X509* cert);

/// The S/MIME (multipart/signed, detached, text/plain) signature of `text` by `ca`.
std::string smime_sign(const std::string& text, X509* ca, EVP_PKEY* ca_key);
/// The text `file` signs, when its S/MIME signature verifies against `ca` (the chain only: no
/// time check); throws InputError naming the file otherwise.
std::string smime_verified_text(const std::filesystem::path& file, X509* ca);

/// Empty when `cert` is issued by `ca` and valid at `now`; otherwise why not (OpenSSL's words).
std::string verify_certificate(X509* cert, X509* ca, std::time_t now);
/// True when `key` is the private key of `cert`.
bool key_matches(X509* cert, EVP_PKEY* key);

}  // namespace uavinspect::runtime::crypto
