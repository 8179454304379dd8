#!/usr/bin/env bash
# DDS-Security credentials for vpr participants, with plain openssl (docs/security.md).
#
#   make_credentials.sh [options] OUT_DIR NAME:ROLE[+ROLE...] ...   issue (or re-issue) participants
#   make_credentials.sh [options] --revoke NAME OUT_DIR             revoke NAME's certificate
#
# Roles (their topics: docs/security.md, "Roles"): matcher, mapper, localiser, admin, observer, camera.
# OUT_DIR/ca/ holds the two CAs (identity: signs certificates and the revocation list; permissions:
# signs governance and permissions documents) and their private keys: keep it on the machine that
# issues credentials. OUT_DIR/participants/NAME/ is what NAME's host gets: every file a vpr
# participant reads with --security DIR (identity_ca.pem permissions_ca.pem governance.p7s
# permissions.p7s cert.pem key.pem identity_crl.pem).
#
# Re-running with an existing OUT_DIR keeps its CAs. Listed participants get a new key, certificate
# and permissions document; a participant's previous certificate is revoked (its permissions may grant
# more than the new ones). The governance document and the revocation list are re-signed and copied
# into every participant folder on each run: deploy them to every host, then restart.
set -euo pipefail
umask 077

usage() {
  sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//'
  cat <<'EOF'
Options:
  --namespace NS              topics rt/NS/vpr/... instead of rt/vpr/... (ROS 2 names: letters, digits, _ and /)
  --domains LIST              DDS domains governed and granted: N, A-B or a comma list (default 0-232)
  --days N                    validity of certificates and permissions issued now (default 365)
  --ca-days N                 validity of CAs created now, and of the revocation list (default 3650)
  --org NAME                  O= of every subject (default vpr)
  --rtps-protection KIND      every RTPS message: NONE (default), SIGN, ENCRYPT, SIGN_WITH_ORIGIN_AUTHENTICATION
                              or ENCRYPT_WITH_ORIGIN_AUTHENTICATION (not with Debian's Fast DDS 2.9.1: docs/security.md)
  --metadata-protection KIND  each topic's submessages, same kinds (default ENCRYPT_WITH_ORIGIN_AUTHENTICATION)
  --request-protection KIND   the same for the request topics enrolments, queries, commands, which only
                              matchers read (default ENCRYPT: docs/security.md, "Governance")
  --data-protection KIND      each topic's payload: NONE (default), SIGN or ENCRYPT
  -h, --help
EOF
}

die() { echo "make_credentials.sh: $*" >&2; exit 1; }
usage_error() { echo "make_credentials.sh: $*" >&2; echo "run with --help for usage" >&2; exit 2; }

command -v openssl >/dev/null || die "openssl not found (Debian: apt-get install openssl)"

days=365 ca_days=3650 revoke=""
# The deployment's settings (namespace, domains, org, protection kinds): an option given now wins, then
# what OUT_DIR was made with (OUT_DIR/settings), then the default. So a re-run that only re-issues a
# participant keeps the deployment's rules.
declare -A given=()
positional=()
while [ $# -gt 0 ]; do
  case "$1" in
    --namespace) given[namespace]=${2?--namespace needs a value}; shift 2 ;;
    --domains) given[domains]=${2?--domains needs a value}; shift 2 ;;
    --org) given[org]=${2?--org needs a value}; shift 2 ;;
    --rtps-protection) given[rtps_protection]=${2?--rtps-protection needs a value}; shift 2 ;;
    --metadata-protection) given[metadata_protection]=${2?--metadata-protection needs a value}; shift 2 ;;
    --request-protection) given[request_protection]=${2?--request-protection needs a value}; shift 2 ;;
    --data-protection) given[data_protection]=${2?--data-protection needs a value}; shift 2 ;;
    --days) days=${2?--days needs a value}; shift 2 ;;
    --ca-days) ca_days=${2?--ca-days needs a value}; shift 2 ;;
    --revoke) revoke=${2?--revoke needs a participant name}; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    --) shift; positional+=("$@"); break ;;
    -*) usage_error "unknown option '$1'" ;;
    *) positional+=("$1"); shift ;;
  esac
done
[ ${#positional[@]} -ge 1 ] || usage_error "missing OUT_DIR"
out=${positional[0]}
specs=("${positional[@]:1}")

declare -A saved=()
if [ -f "$out/settings" ]; then
  while IFS='=' read -r key value; do
    case "$key" in namespace|domains|org|rtps_protection|metadata_protection|request_protection|data_protection) saved[$key]=$value ;; esac
  done <"$out/settings"
fi
setting() {  # setting NAME DEFAULT
  if [ -n "${given[$1]+x}" ]; then echo "${given[$1]}"; elif [ -n "${saved[$1]+x}" ]; then echo "${saved[$1]}"; else echo "$2"; fi
}
namespace=$(setting namespace "") domains=$(setting domains 0-232) org=$(setting org vpr)
# The measured choice (docs/security.md, "Governance"): every submessage of every topic's writers and
# readers (data, heartbeats, acknowledgements) encrypted once with its endpoint's key, which only the
# endpoints permitted to match it receive; no second pass over the payload. A MAC per receiver (origin
# authentication) where several clients receive one writer (answers, status), so that none can forge
# the matcher's messages towards the others; not on the request topics, whose writers' keys reach the
# matchers only, where it cost a third of the security's CPU. Not RTPS-message protection: Debian's
# Fast DDS 2.9.1 packs messages without room for its encryption and aborts on a full one (#2379).
rtps_protection=$(setting rtps_protection NONE)
metadata_protection=$(setting metadata_protection ENCRYPT_WITH_ORIGIN_AUTHENTICATION)
request_protection=$(setting request_protection ENCRYPT)
data_protection=$(setting data_protection NONE)

# ---- validation of every argument before anything is written ----------------------------------------
[[ "$days" =~ ^[1-9][0-9]{0,4}$ ]] || usage_error "--days '$days' is not a whole number of days >= 1"
[[ "$ca_days" =~ ^[1-9][0-9]{0,4}$ ]] || usage_error "--ca-days '$ca_days' is not a whole number of days >= 1"
[[ "$org" =~ ^[A-Za-z0-9][A-Za-z0-9_.-]*$ ]] || usage_error "--org '$org': use letters, digits, '_', '.', '-'"
for kind in "$rtps_protection" "$metadata_protection" "$request_protection"; do
  [[ "$kind" =~ ^(NONE|SIGN|ENCRYPT)(_WITH_ORIGIN_AUTHENTICATION)?$ ]] ||
    usage_error "protection kind '$kind' is not NONE, SIGN, ENCRYPT, SIGN_WITH_ORIGIN_AUTHENTICATION or ENCRYPT_WITH_ORIGIN_AUTHENTICATION"
done
[[ "$data_protection" =~ ^(NONE|SIGN|ENCRYPT)$ ]] || usage_error "data protection kind '$data_protection' is not NONE, SIGN or ENCRYPT"
[ "$rtps_protection" = NONE ] || echo "make_credentials.sh: warning: rtps protection $rtps_protection: Debian's Fast DDS" \
  "2.9.1 aborts (an assertion) or drops messages when a full RTPS message is encrypted (Fast DDS issue #2379);" \
  "the shipped choice is --rtps-protection NONE --metadata-protection ENCRYPT_WITH_ORIGIN_AUTHENTICATION" \
  "(docs/security.md, \"Governance\")" >&2
# Topic names are fnmatch patterns in the documents: no wildcard may reach them through the namespace.
# The rule of the services' Topics(ns) (idl/dds/topics.cc): one leading and one trailing '/' dropped,
# then ROS 2 name tokens (letters, digits, '_'; not starting with a digit) separated by single '/',
# at most 200 bytes; so the names granted are exactly the names the services use.
namespace=${namespace#/}; namespace=${namespace%/}
if [ -n "$namespace" ]; then
  [[ "$namespace" =~ ^[A-Za-z_][A-Za-z0-9_]*(/[A-Za-z_][A-Za-z0-9_]*)*$ ]] ||
    usage_error "--namespace '$namespace': use letters, digits and '_' (a part must not start with a digit), parts separated by single '/'"
  [ "${#namespace}" -le 200 ] || usage_error "--namespace '$namespace' is longer than 200 bytes"
fi

# --domains: "0-232", "7" or "3,7,10-20" -> the <domains> element of both documents.
domains_xml=""
IFS=',' read -r -a domain_parts <<<"$domains"
[ ${#domain_parts[@]} -ge 1 ] || usage_error "--domains is empty"
for part in "${domain_parts[@]}"; do
  if [[ "$part" =~ ^([0-9]{1,3})$ ]] && [ "$part" -le 232 ]; then
    domains_xml+="<id>$((10#$part))</id>"
  elif [[ "$part" =~ ^([0-9]{1,3})-([0-9]{1,3})$ ]] && [ "${BASH_REMATCH[1]}" -le "${BASH_REMATCH[2]}" ] &&
       [ "${BASH_REMATCH[2]}" -le 232 ]; then
    domains_xml+="<id_range><min>$((10#${BASH_REMATCH[1]}))</min><max>$((10#${BASH_REMATCH[2]}))</max></id_range>"
  else
    usage_error "--domains part '$part' is not a domain id N or a range A-B within 0-232"
  fi
done

valid_roles="matcher mapper localiser admin observer camera"
names=() roles=()
for spec in "${specs[@]}"; do
  [[ "$spec" == *:* ]] || usage_error "participant '$spec' is not NAME:ROLE (roles: $valid_roles)"
  name=${spec%%:*} role=${spec#*:}
  [[ "$name" =~ ^[A-Za-z0-9][A-Za-z0-9_.-]{0,63}$ ]] ||
    usage_error "participant name '$name': 1-64 letters, digits, '_', '.', '-' (starting with a letter or digit)"
  IFS='+' read -r -a parts <<<"$role"
  [ ${#parts[@]} -ge 1 ] || usage_error "participant '$name' has no role"
  for r in "${parts[@]}"; do
    [[ " $valid_roles " == *" $r "* ]] || usage_error "participant '$name': unknown role '$r' (roles: $valid_roles)"
  done
  for n in "${names[@]+"${names[@]}"}"; do [ "$n" != "$name" ] || usage_error "participant '$name' is listed twice"; done
  names+=("$name") roles+=("$role")
done
if [ -n "$revoke" ]; then
  [ ${#specs[@]} -eq 0 ] || usage_error "--revoke takes only OUT_DIR (revoke first, then re-issue in another run)"
  [ -f "$out/participants/$revoke/cert.pem" ] || die "--revoke $revoke: no participant '$revoke' in '$out/participants'"
elif [ ${#specs[@]} -eq 0 ] && [ ! -f "$out/ca/identity_ca.pem" ]; then
  usage_error "no participants given and no CAs in '$out' yet"
fi

# ---- the CAs: created once, kept on re-runs -----------------------------------------------------------
ca=$out/ca
mkdir -p "$ca/issued" "$out/participants"
out=$(cd "$out" && pwd) ca=$out/ca
exec 9>"$ca/.lock"
flock -n 9 || die "another make_credentials.sh is working on '$out'"
# Validity starts an hour back: a host whose clock lags a little still accepts what was issued now.
now() { date -u -d '-1 hour' +%Y-%m-%dT%H:%M:%S; }
start_date() { date -u -d '-1 hour' +%Y%m%d%H%M%SZ; }
days_from_now() { date -u -d "+$1 days" +%Y-%m-%dT%H:%M:%S; }

# openssl ca keeps the identity CA's record of every certificate (index.txt): revocation and the
# CRL come from it.
cat >"$ca/identity_ca.cnf" <<EOF
[ req ]
distinguished_name = req_subject
[ req_subject ]
[ ca ]
default_ca = identity_ca
[ identity_ca ]
dir = $ca
database = \$dir/index.txt
new_certs_dir = \$dir/issued
certificate = \$dir/identity_ca.pem
private_key = \$dir/identity_ca.key
crlnumber = \$dir/crlnumber
rand_serial = yes
default_md = sha256
default_crl_days = $ca_days
unique_subject = no
policy = any_subject
copy_extensions = none
[ any_subject ]
organizationName = supplied
commonName = supplied
[ participant ]
basicConstraints = critical, CA:false
keyUsage = critical, digitalSignature, keyAgreement
subjectKeyIdentifier = hash
authorityKeyIdentifier = keyid
[ identity_ca_cert ]
basicConstraints = critical, CA:true, pathlen:0
keyUsage = critical, keyCertSign, cRLSign
subjectKeyIdentifier = hash
[ permissions_ca_cert ]
# It signs the S/MIME documents itself: digitalSignature (S/MIME verification checks it).
basicConstraints = critical, CA:true, pathlen:0
keyUsage = critical, digitalSignature, keyCertSign, cRLSign
subjectKeyIdentifier = hash
EOF
[ -f "$ca/index.txt" ] || : >"$ca/index.txt"
[ -f "$ca/crlnumber" ] || echo 01 >"$ca/crlnumber"

make_ca() {  # make_ca NAME "Common Name"
  local name=$1 cn=$2
  if [ -f "$ca/$name.pem" ] && [ -f "$ca/$name.key" ]; then return; fi
  [ ! -f "$ca/$name.pem" ] && [ ! -f "$ca/$name.key" ] ||
    die "'$ca' has only one of $name.pem and $name.key: restore the other or remove both to start a new CA"
  openssl ecparam -name prime256v1 -genkey -noout -out "$ca/$name.key"
  openssl req -new -x509 -sha256 -key "$ca/$name.key" -days "$ca_days" -subj "/O=$org/CN=$cn" \
    -config "$ca/identity_ca.cnf" -extensions "${name}_cert" -out "$ca/$name.pem"
  echo "created $name: $(openssl x509 -noout -subject -nameopt RFC2253 -in "$ca/$name.pem")"
}
make_ca identity_ca "$org identity CA"
make_ca permissions_ca "$org permissions CA"

sign_document() {  # sign_document XML P7S: S/MIME signed by the permissions CA, as DDS-Security wants
  openssl smime -sign -text -in "$1" -out "$2" -signer "$ca/permissions_ca.pem" -inkey "$ca/permissions_ca.key"
}

# ---- governance: one document for the whole deployment -----------------------------------------------
# Authentication is always required (no unauthenticated participant joins); discovery and liveliness
# of every topic are encrypted; the RTPS / metadata / payload protection kinds are the measured choice
# (docs/security.md, "Governance"). The first topic rule that matches a topic applies: the request
# topics', then '*'.
prefix="rt/vpr"; [ -z "$namespace" ] || prefix="rt/$namespace/vpr"
topic_rule() {  # topic_rule EXPRESSION METADATA_KIND
  cat <<EOF
        <topic_rule>
          <topic_expression>$1</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>$2</metadata_protection_kind>
          <data_protection_kind>$data_protection</data_protection_kind>
        </topic_rule>
EOF
}
topic_rules=""
for t in enrolments queries commands; do topic_rules+=$(topic_rule "$prefix/$t" "$request_protection")$'\n'; done
topic_rules+=$(topic_rule "*" "$metadata_protection")
cat >"$out/governance.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>$domains_xml</domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>$rtps_protection</rtps_protection_kind>
      <topic_access_rules>
$topic_rules
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
sign_document "$out/governance.xml" "$out/governance.p7s"

# ---- roles: the topics each may publish and subscribe (wire-v2 topic table) ----------------------------
publish_of() {
  case "$1" in
    matcher) echo "$prefix/answers $prefix/matcher_status" ;;
    mapper) echo "$prefix/enrolments $prefix/queries $prefix/extractor_status" ;;
    localiser) echo "$prefix/queries $prefix/extractor_status" ;;
    admin) echo "$prefix/commands" ;;
    observer) echo "" ;;
    camera) echo "rt/*/image_raw rt/*/image_raw/compressed" ;;
  esac
}
subscribe_of() {
  case "$1" in
    matcher) echo "$prefix/enrolments $prefix/queries $prefix/commands" ;;
    mapper|localiser) echo "$prefix/answers $prefix/matcher_status rt/*/image_raw rt/*/image_raw/compressed" ;;
    admin) echo "$prefix/answers $prefix/matcher_status $prefix/extractor_status" ;;
    observer) echo "$prefix/matcher_status $prefix/extractor_status" ;;
    camera) echo "" ;;
  esac
}
topics_xml() {  # topics_xml publish|subscribe ROLES: the union over the roles, each topic once
  local direction=$1 role_list=$2 all="" r t
  IFS='+' read -r -a parts <<<"$role_list"
  for r in "${parts[@]}"; do all+=" $("${direction}_of" "$r")"; done
  for t in $(tr ' ' '\n' <<<"$all" | sed '/^$/d' | sort -u); do echo "<topic>$t</topic>"; done
}

# permissions_xml NAME SUBJECT ROLES NOT_AFTER: one grant; ROLES "" = none (a revoked participant).
permissions_xml() {
  local name=$1 subject=$2 role_list=$3 not_after=$4 rule=""
  if [ -n "$role_list" ]; then
    local pub sub
    pub=$(topics_xml publish "$role_list") sub=$(topics_xml subscribe "$role_list")
    rule="      <allow_rule>
        <domains>$domains_xml</domains>"
    [ -z "$pub" ] || rule+="
        <publish><topics>$(tr -d '\n' <<<"$pub")</topics></publish>"
    [ -z "$sub" ] || rule+="
        <subscribe><topics>$(tr -d '\n' <<<"$sub")</topics></subscribe>"
    rule+="
      </allow_rule>"
  fi
  cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="${name}_${role_list:-revoked}">
      <subject_name>$subject</subject_name>
      <validity><not_before>$(now)</not_before><not_after>$not_after</not_after></validity>
$rule
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
}

# Revokes every still-valid certificate of subject /O=org/CN=NAME in the identity CA's index.
revoke_previous() {
  local name=$1 serial
  for serial in $(awk -F'\t' -v s="/O=$org/CN=$name" '$1 == "V" && $6 == s { print $4 }' "$ca/index.txt"); do
    openssl ca -config "$ca/identity_ca.cnf" -revoke "$ca/issued/$serial.pem" -crl_reason superseded 2>/dev/null
    echo "revoked certificate $serial of '$name'"
  done
}

issue() {  # issue NAME ROLES
  local name=$1 role_list=$2 dir=$out/participants/$1 tmp
  tmp=$(mktemp -d "$out/participants/.$name.XXXXXX")
  openssl ecparam -name prime256v1 -genkey -noout -out "$tmp/key.pem"
  openssl req -new -sha256 -key "$tmp/key.pem" -subj "/O=$org/CN=$name" -out "$tmp/cert.csr"
  revoke_previous "$name"
  openssl ca -batch -notext -config "$ca/identity_ca.cnf" -extensions participant -startdate "$(start_date)" -days "$days" \
    -in "$tmp/cert.csr" -out "$tmp/cert.pem" 2>/dev/null || die "openssl ca could not issue a certificate for '$name'"
  local subject
  subject=$(openssl x509 -noout -subject -nameopt RFC2253 -in "$tmp/cert.pem" | sed 's/^subject=//')
  permissions_xml "$name" "$subject" "$role_list" "$(days_from_now "$days")" >"$tmp/permissions.xml"
  sign_document "$tmp/permissions.xml" "$tmp/permissions.p7s"
  echo "$role_list" >"$tmp/role"
  rm -f "$tmp/cert.csr"
  rm -rf "$dir"
  mv "$tmp" "$dir"
  echo "issued $name ($role_list): $subject, serial $(openssl x509 -noout -serial -in "$dir/cert.pem" | sed 's/^serial=//')"
}

if [ -n "$revoke" ]; then
  revoke_previous "$revoke"
  # Its folder keeps a certificate no peer accepts and a grant of nothing: restarted as it is, the
  # participant refuses to start and names the revocation (docs/security.md, "Revocation").
  dir=$out/participants/$revoke
  subject=$(openssl x509 -noout -subject -nameopt RFC2253 -in "$dir/cert.pem" | sed 's/^subject=//')
  permissions_xml "$revoke" "$subject" "" "$(now)" >"$dir/permissions.xml"
  sign_document "$dir/permissions.xml" "$dir/permissions.p7s"
  echo "revoked" >"$dir/role"
fi
for i in "${!names[@]}"; do issue "${names[$i]}" "${roles[$i]}"; done

# ---- the revocation list and the shared files, into every participant folder ---------------------------
openssl ca -gencrl -config "$ca/identity_ca.cnf" -out "$ca/identity_crl.pem" 2>/dev/null ||
  die "openssl ca could not write the revocation list"
for dir in "$out"/participants/*/; do
  [ -f "$dir/cert.pem" ] || continue
  cp "$ca/identity_ca.pem" "$dir/identity_ca.pem"
  cp "$ca/permissions_ca.pem" "$dir/permissions_ca.pem"
  cp "$out/governance.p7s" "$dir/governance.p7s"
  cp "$ca/identity_crl.pem" "$dir/identity_crl.pem"
done
changed=""
for key in domains rtps_protection metadata_protection request_protection data_protection; do
  [ -z "${saved[$key]+x}" ] || [ "${saved[$key]}" = "${!key}" ] || changed+=" $key ${saved[$key]} -> ${!key};"
done
[ -z "$changed" ] || echo "governance changed:$changed deploy governance.p7s to every host and restart them all"
printf '%s\n' "namespace=$namespace" "domains=$domains" "org=$org" "rtps_protection=$rtps_protection" \
  "metadata_protection=$metadata_protection" "request_protection=$request_protection" \
  "data_protection=$data_protection" >"$out/settings"
echo "credentials in $out/participants/ (governance: rtps $rtps_protection, metadata $metadata_protection," \
  "requests $request_protection," \
  "data $data_protection; domains $domains${namespace:+; namespace $namespace})"
