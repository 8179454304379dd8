#!/usr/bin/env bash
# deploy/security/make_credentials.sh as a command: bad arguments are refused naming the value (exit 2,
# nothing written), a re-run keeps the CAs and the deployment's settings, re-issuing revokes the
# previous certificate, and the documents say what the role table says. Skips without openssl.
set -uo pipefail
script=${1:?usage: make_credentials_test.sh SCRIPT}
command -v openssl >/dev/null || { echo "skipped: openssl not found"; exit 0; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAILED: $*"; failures=$((failures + 1)); }
expect_refused() {  # expect_refused "what it must say" args...
  local want=$1 out code
  shift
  out=$(bash "$script" "$@" 2>&1)
  code=$?
  [ $code -eq 2 ] || fail "'$*' exited $code, not 2: $out"
  [[ "$out" == *"$want"* ]] || fail "'$*' did not say '$want': $out"
}

# Bad arguments: exit 2, naming what is wrong, and nothing written.
expect_refused "unknown role 'wizard'" "$tmp/bad" x:wizard
expect_refused "participant 'x' is not NAME:ROLE" "$tmp/bad" x
expect_refused "participant name 'a b'" "$tmp/bad" "a b:mapper"
expect_refused "participant 'x' is listed twice" "$tmp/bad" x:mapper x:admin
expect_refused "--domains part '233'" --domains 233 "$tmp/bad" x:mapper
expect_refused "--domains part '9-3'" --domains 9-3 "$tmp/bad" x:mapper
expect_refused "--namespace 'a/*'" --namespace 'a/*' "$tmp/bad" x:mapper
expect_refused "--namespace '2fleet'" --namespace 2fleet "$tmp/bad" x:mapper  # Topics(ns) refuses it too
expect_refused "protection kind 'STRONG'" --rtps-protection STRONG "$tmp/bad" x:mapper
expect_refused "--days '0'" --days 0 "$tmp/bad" x:mapper
expect_refused "unknown option '--bogus'" --bogus "$tmp/bad" x:mapper
[ ! -e "$tmp/bad" ] || fail "a refused run wrote $tmp/bad"

# A deployment, then a re-run: same CAs, the settings of the first run, the previous certificate revoked.
out=$tmp/d
bash "$script" --domains 3,7-9 --namespace fleet1 "$out" r1:mapper o1:observer >/dev/null || fail "first run failed"
ca_before=$(openssl x509 -noout -fingerprint -sha256 -in "$out/ca/identity_ca.pem")
serial_before=$(openssl x509 -noout -serial -in "$out/participants/r1/cert.pem")
bash "$script" "$out" r1:localiser >/dev/null || fail "re-run failed"
[ "$(openssl x509 -noout -fingerprint -sha256 -in "$out/ca/identity_ca.pem")" = "$ca_before" ] || fail "the identity CA changed"
serial_after=$(openssl x509 -noout -serial -in "$out/participants/r1/cert.pem")
[ "$serial_after" != "$serial_before" ] || fail "r1 was not given a new certificate"
grep -q "<domains><id>3</id><id_range><min>7</min><max>9</max></id_range></domains>" "$out/governance.xml" ||
  fail "the governance lost --domains 3,7-9 on the re-run"
grep -q "<topic>rt/fleet1/vpr/queries</topic>" "$out/participants/r1/permissions.xml" || fail "the namespace was lost"
grep -q "<topic>rt/fleet1/vpr/enrolments</topic>" "$out/participants/r1/permissions.xml" && fail "a localiser may enrol"
openssl crl -noout -text -in "$out/participants/o1/identity_crl.pem" | grep -q "Serial Number: ${serial_before#serial=}" ||
  fail "the superseded certificate is not in the revocation list every folder got"
openssl verify -crl_check -CAfile "$out/ca/identity_ca.pem" -CRLfile "$out/ca/identity_crl.pem" \
  "$out/participants/r1/cert.pem" >/dev/null || fail "the new certificate does not verify"
# The subject every grant names is the certificate's, RFC 2253.
subject=$(openssl x509 -noout -subject -nameopt RFC2253 -in "$out/participants/o1/cert.pem")
[ "$subject" = "subject=CN=o1,O=vpr" ] || fail "o1's subject is '$subject'"
grep -q "<subject_name>CN=o1,O=vpr</subject_name>" "$out/participants/o1/permissions.xml" || fail "o1's grant names another subject"
# An observer publishes nothing.
grep -q "<publish>" "$out/participants/o1/permissions.xml" && fail "an observer may publish"
# Both documents verify against the permissions CA.
for doc in "$out/governance.p7s" "$out/participants/o1/permissions.p7s"; do
  openssl smime -verify -in "$doc" -CAfile "$out/ca/permissions_ca.pem" -out /dev/null 2>/dev/null || fail "$doc does not verify"
done
# The shipped governance (docs/security.md, "Governance"): nobody unauthenticated joins, every topic needs
# a grant, discovery and liveliness encrypted, every topic's submessages encrypted (with origin
# authentication but on the request topics, namespaced), and no RTPS-message protection (which Debian's
# Fast DDS 2.9.1 aborts on).
for rule in "<allow_unauthenticated_participants>false<" "<enable_join_access_control>true<" \
    "<discovery_protection_kind>ENCRYPT<" "<liveliness_protection_kind>ENCRYPT<" "<rtps_protection_kind>NONE<" \
    "<enable_read_access_control>true<" "<enable_write_access_control>true<" \
    "<metadata_protection_kind>ENCRYPT_WITH_ORIGIN_AUTHENTICATION<" "<data_protection_kind>NONE<"; do
  grep -q "$rule" "$out/governance.xml" || fail "the shipped governance lacks $rule"
done
[ "$(grep -c "<topic_rule>" "$out/governance.xml")" -eq 4 ] || fail "the governance has not 4 topic rules"
for t in enrolments queries commands; do
  grep -A6 "<topic_expression>rt/fleet1/vpr/$t</topic_expression>" "$out/governance.xml" |
    grep -q "<metadata_protection_kind>ENCRYPT</metadata_protection_kind>" || fail "no ENCRYPT rule for rt/fleet1/vpr/$t"
done
grep -A6 "<topic_expression>\*</topic_expression>" "$out/governance.xml" |
  grep -q "<metadata_protection_kind>ENCRYPT_WITH_ORIGIN_AUTHENTICATION<" || fail "the '*' rule lacks origin authentication"
# The last rule is '*' (the first rule that matches applies).
[ "$(grep -o "<topic_expression>[^<]*" "$out/governance.xml" | tail -n 1)" = "<topic_expression>*" ] ||
  fail "'*' is not the last topic rule"
# Another choice is kept by a re-run, and one with RTPS-message protection is warned about.
out_text=$(bash "$script" --rtps-protection ENCRYPT "$tmp/rtps" x:mapper 2>&1) || fail "--rtps-protection ENCRYPT failed"
[[ "$out_text" == *"warning: rtps protection ENCRYPT"*"#2379"* ]] || fail "no warning for RTPS-message protection: $out_text"
grep -q "<rtps_protection_kind>ENCRYPT<" "$tmp/rtps/governance.xml" || fail "--rtps-protection ENCRYPT was not written"

# Revocation of a name that does not exist, then of one that does.
out_text=$(bash "$script" --revoke nobody "$out" 2>&1) && fail "--revoke nobody succeeded"
[[ "$out_text" == *"no participant 'nobody'"* ]] || fail "--revoke nobody said: $out_text"
bash "$script" --revoke o1 "$out" >/dev/null || fail "--revoke o1 failed"
openssl verify -crl_check -CAfile "$out/ca/identity_ca.pem" -CRLfile "$out/ca/identity_crl.pem" \
  "$out/participants/o1/cert.pem" >/dev/null 2>&1 && fail "o1's certificate still verifies after --revoke"
grep -q "<allow_rule>" "$out/participants/o1/permissions.xml" && fail "o1's revoked permissions still allow something"

[ $failures -eq 0 ] && echo "make_credentials.sh: all checks passed"
exit $((failures > 0))
