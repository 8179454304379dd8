#include "dds/credential_check.h"

#include <openssl/bn.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "dds/security_documents.h"
#include "util/check.h"

namespace vpr::dds {

namespace {

template <typename T, void (*F)(T*)>
struct Deleter {
  void operator()(T* p) const { F(p); }
};
void FreeBio(BIO* b) { BIO_free(b); }
using Bio = std::unique_ptr<BIO, Deleter<BIO, FreeBio>>;
using Certificate = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using RevocationList = std::unique_ptr<X509_CRL, Deleter<X509_CRL, X509_CRL_free>>;
using PrivateKey = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreContext = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

// Throws "DDS-Security <what> '<path>' <parts...>" unless `ok`.
template <typename... Args>
void Require(bool ok, const std::string& path, const std::string& what, const Args&... parts) {
  if (!ok) Fail("DDS-Security ", what, " '", path, "' ", parts...);
}

// The reason OpenSSL gave for the last failure, and its error queue emptied.
std::string OpensslReason() {
  std::string reason;
  while (const unsigned long e = ERR_get_error()) {
    char buffer[256];
    ERR_error_string_n(e, buffer, sizeof buffer);
    reason = buffer;  // the first queued error is the deepest; the last says what was being done
  }
  return reason.empty() ? "no reason given" : reason;
}

std::string ReadFile(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  Require(bool(in), path, what, "cannot be read");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

Bio MemoryBio(const std::string& bytes) { return Bio(BIO_new_mem_buf(bytes.data(), static_cast<int>(bytes.size()))); }

std::string BioText(BIO* bio) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(bio, &data);
  return n > 0 ? std::string(data, static_cast<size_t>(n)) : std::string();
}

Certificate ReadCertificate(const std::string& path, const std::string& what) {
  const std::string bytes = ReadFile(path, what);
  Bio bio = MemoryBio(bytes);
  Certificate cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  Require(cert != nullptr, path, what, "is not a PEM certificate (", OpensslReason(), ")");
  return cert;
}

std::time_t TimeOf(const ASN1_TIME* t) {
  std::tm tm{};
  if (t == nullptr || ASN1_TIME_to_tm(t, &tm) != 1) return 0;
  return ::timegm(&tm);
}

std::string SubjectOf(X509* cert) {
  Bio bio(BIO_new(BIO_s_mem()));
  // Fast DDS prints certificate subjects this way for the grants' subject_name.
  X509_NAME_print_ex(bio.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB);
  return BioText(bio.get());
}

std::string SerialOf(X509* cert) {
  std::unique_ptr<BIGNUM, Deleter<BIGNUM, BN_free>> bn(ASN1_INTEGER_to_BN(X509_get0_serialNumber(cert), nullptr));
  char* hex = bn ? BN_bn2hex(bn.get()) : nullptr;
  const std::string out = hex ? hex : "?";
  OPENSSL_free(hex);
  return out;
}

// A certificate authority must itself be current at `now`.
void CheckAuthorityValidity(X509* ca, const std::string& path, const std::string& what, std::time_t now) {
  const std::time_t from = TimeOf(X509_get0_notBefore(ca)), to = TimeOf(X509_get0_notAfter(ca));
  Require(now >= from, path, what, "is not valid before ", FormatUtcDateTime(from), " (is this host's clock right?)");
  Require(now <= to, path, what, "expired on ", FormatUtcDateTime(to), "; every credential it signed must be re-issued");
}

Store StoreOf(X509* ca, std::time_t now) {
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  X509_VERIFY_PARAM_set_time(X509_STORE_get0_param(store.get()), now);
  return store;
}

// The identity chain: cert.pem issued by identity_ca.pem, current, not revoked.
void CheckCertificate(const SecurityFiles& f, X509* ca, X509* cert, std::time_t now) {
  const std::string what = "participant certificate";
  RevocationList crl;
  if (!f.revocation_list.empty()) {
    const std::string crl_what = "revocation list";
    const std::string bytes = ReadFile(f.revocation_list, crl_what);
    Bio bio = MemoryBio(bytes);
    crl.reset(PEM_read_bio_X509_CRL(bio.get(), nullptr, nullptr, nullptr));
    Require(crl != nullptr, f.revocation_list, crl_what, "is not a PEM certificate revocation list (", OpensslReason(),
            ")");
    Require(X509_CRL_verify(crl.get(), X509_get0_pubkey(ca)) == 1, f.revocation_list, crl_what,
            "is not signed by the identity CA '", f.identity_ca, "'");
    const ASN1_TIME* next = X509_CRL_get0_nextUpdate(crl.get());
    Require(next == nullptr || now <= TimeOf(next), f.revocation_list, crl_what, "expired on ",
            FormatUtcDateTime(TimeOf(next)), "; re-run make_credentials.sh to sign a current one");
    X509_REVOKED* entry = nullptr;
    Require(X509_CRL_get0_by_cert(crl.get(), &entry, cert) != 1, f.certificate, what, "(", SubjectOf(cert),
            ", serial ", SerialOf(cert), ") is revoked by '", f.revocation_list, "' since ",
            FormatUtcDateTime(entry ? TimeOf(X509_REVOKED_get0_revocationDate(entry)) : 0),
            "; this participant needs newly issued credentials");
  }
  Store store = StoreOf(ca, now);
  if (crl) {
    X509_STORE_add_crl(store.get(), crl.get());
    X509_STORE_set_flags(store.get(), X509_V_FLAG_CRL_CHECK);
  }
  StoreContext ctx(X509_STORE_CTX_new());
  X509_STORE_CTX_init(ctx.get(), store.get(), cert, nullptr);
  const bool ok = X509_verify_cert(ctx.get()) == 1;
  const int error = X509_STORE_CTX_get_error(ctx.get());
  if (ok) return;
  const std::time_t from = TimeOf(X509_get0_notBefore(cert)), to = TimeOf(X509_get0_notAfter(cert));
  switch (error) {
    case X509_V_ERR_CERT_HAS_EXPIRED:
      Fail("DDS-Security ", what, " '", f.certificate, "' expired on ", FormatUtcDateTime(to),
           "; issue a new one with make_credentials.sh");
    case X509_V_ERR_CERT_NOT_YET_VALID:
      Fail("DDS-Security ", what, " '", f.certificate, "' is not valid before ", FormatUtcDateTime(from),
           " (is this host's clock right?)");
    case X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT:
    case X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT_LOCALLY:
    case X509_V_ERR_UNABLE_TO_VERIFY_LEAF_SIGNATURE:
    case X509_V_ERR_CERT_SIGNATURE_FAILURE:
    case X509_V_ERR_DEPTH_ZERO_SELF_SIGNED_CERT:
      Fail("DDS-Security ", what, " '", f.certificate, "' (", SubjectOf(cert), ") is not issued by the identity CA '",
           f.identity_ca, "' (", SubjectOf(ca), "): it belongs to another deployment's CA");
    default:
      Fail("DDS-Security ", what, " '", f.certificate, "' does not verify against the identity CA '", f.identity_ca,
           "': ", X509_verify_cert_error_string(error));
  }
}

int NoPassword(char*, int, int, void*) { return 0; }  // an encrypted key fails instead of prompting

void CheckPrivateKey(const SecurityFiles& f, X509* cert) {
  const std::string what = "private key";
  struct stat st {};
  Require(::stat(f.private_key.c_str(), &st) == 0, f.private_key, what, "cannot be read");
  std::ostringstream mode;
  mode << std::oct << (st.st_mode & 0777);
  Require((st.st_mode & (S_IROTH | S_IWOTH)) == 0, f.private_key, what, "is readable or writable by every user (mode ",
          mode.str(), "); chmod 600 it");
  const std::string bytes = ReadFile(f.private_key, what);
  Bio bio = MemoryBio(bytes);
  PrivateKey key(PEM_read_bio_PrivateKey(bio.get(), nullptr, NoPassword, nullptr));
  Require(key != nullptr, f.private_key, what, "is not an unencrypted PEM private key (", OpensslReason(), ")");
  Require(X509_check_private_key(cert, key.get()) == 1, f.private_key, what,
          "is not the key of the participant certificate '", f.certificate, "' (", SubjectOf(cert), ")");
  OpensslReason();  // X509_check_private_key queues an error on a mismatch
}

// The XML that `path` (S/MIME, signed by the permissions CA) carries.
std::string VerifiedDocument(const std::string& path, const std::string& what, X509* permissions_ca,
                             const std::string& permissions_ca_path, std::time_t now) {
  const std::string bytes = ReadFile(path, what);
  Bio bio = MemoryBio(bytes);
  BIO* content_raw = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(bio.get(), &content_raw));
  Bio content(content_raw);
  Require(p7 != nullptr, path, what, "is not an S/MIME signed document (", OpensslReason(),
          "); sign it with 'openssl smime -sign -text' by the permissions CA");
  Store store = StoreOf(permissions_ca, now);
  Bio out(BIO_new(BIO_s_mem()));
  const bool ok = PKCS7_verify(p7.get(), nullptr, store.get(), content.get(), out.get(), PKCS7_TEXT) == 1;
  Require(ok, path, what, "is not signed by the permissions CA '", permissions_ca_path, "' (", SubjectOf(permissions_ca),
          "): ", OpensslReason());
  return BioText(out.get());
}

std::string DomainsText(const std::vector<DomainSet>& sets) {
  std::string s;
  for (const DomainSet& d : sets) s += (s.empty() ? "" : "; ") + d.ToString();
  return s.empty() ? "none" : s;
}

}  // namespace

CheckedCredentials CheckCredentials(const SecurityFiles& f, int domain, std::time_t now) {
  for (const auto& [path, what] : f.Required())
    Require(std::filesystem::is_regular_file(path), path, what,
            "is missing (a credentials folder holds identity_ca.pem, permissions_ca.pem, governance.p7s, "
            "permissions.p7s, cert.pem, key.pem: deploy/security/make_credentials.sh writes them)");
  OpensslReason();  // start from an empty error queue

  Certificate identity_ca = ReadCertificate(f.identity_ca, "identity CA certificate");
  CheckAuthorityValidity(identity_ca.get(), f.identity_ca, "identity CA certificate", now);
  Certificate cert = ReadCertificate(f.certificate, "participant certificate");
  CheckCertificate(f, identity_ca.get(), cert.get(), now);
  CheckPrivateKey(f, cert.get());

  Certificate permissions_ca = ReadCertificate(f.permissions_ca, "permissions CA certificate");
  CheckAuthorityValidity(permissions_ca.get(), f.permissions_ca, "permissions CA certificate", now);

  const std::string governance_what = "governance document";
  const std::string governance =
      VerifiedDocument(f.governance, governance_what, permissions_ca.get(), f.permissions_ca, now);
  const std::vector<DomainSet> governed = GovernedDomains(governance, f.governance);
  Require(std::any_of(governed.begin(), governed.end(), [&](const DomainSet& d) { return d.Contains(domain); }),
          f.governance, governance_what, "governs domains ", DomainsText(governed), ", not domain ", domain,
          " (issue it with make_credentials.sh --domains, or use another --domain)");

  const std::string permissions_what = "permissions document";
  const std::string permissions =
      VerifiedDocument(f.permissions, permissions_what, permissions_ca.get(), f.permissions_ca, now);
  const std::string subject = SubjectOf(cert.get());
  const std::vector<PermissionsGrant> grants = PermissionsGrants(permissions, f.permissions);
  const auto grant = std::find_if(grants.begin(), grants.end(),
                                  [&](const PermissionsGrant& g) { return SameDistinguishedName(g.subject_name, subject); });
  if (grant == grants.end()) {
    std::string named;
    for (const PermissionsGrant& g : grants) named += (named.empty() ? "'" : ", '") + g.subject_name + "'";
    Fail("DDS-Security ", permissions_what, " '", f.permissions, "' has no grant for the subject '", subject,
         "' of the participant certificate '", f.certificate, "' (its grants name ", named,
         "; subjects are compared in RFC 2253 form: openssl x509 -noout -subject -nameopt RFC2253)");
  }
  Require(!grant->allow_domains.empty(), f.permissions, permissions_what, "grant '", grant->name,
          "' allows nothing (revoked credentials?); this participant needs newly issued credentials");
  Require(now >= grant->not_before, f.permissions, permissions_what, "grant '", grant->name, "' is not valid before ",
          FormatUtcDateTime(grant->not_before), " (is this host's clock right?)");
  Require(now <= grant->not_after, f.permissions, permissions_what, "grant '", grant->name, "' expired on ",
          FormatUtcDateTime(grant->not_after), "; issue new permissions with make_credentials.sh");
  Require(std::any_of(grant->allow_domains.begin(), grant->allow_domains.end(),
                      [&](const DomainSet& d) { return d.Contains(domain); }),
          f.permissions, permissions_what, "grant '", grant->name, "' allows domains ",
          DomainsText(grant->allow_domains), ", not domain ", domain);

  const std::time_t cert_end = TimeOf(X509_get0_notAfter(cert.get()));
  return CheckedCredentials{subject, SerialOf(cert.get()), std::min(cert_end, grant->not_after), grant->name};
}

}  // namespace vpr::dds
