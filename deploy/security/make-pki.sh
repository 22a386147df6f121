#!/usr/bin/env bash
# Makes the DDS-Security material of a cosim run (docs/security.md): a CA, an identity per
# participant, the governance document and a permissions document per participant, both
# signed by the CA (which is identity CA and permissions CA at once).
#
# Usage: deploy/security/make-pki.sh OUTDIR [options] [NAME[:ROLE] ...]
#   NAME          participant name (its scenario `name:`; default names below)
#   ROLE          what it may publish and subscribe: orchestrator, logger, motor, vehicle,
#                 terrain, launcher, cli, replay (default: the role named NAME; cosim-launcher
#                 is launcher, cosim-cli is cli, cosim-replay is replay)
#   --days N                 identities and permissions valid from now for N days (365)
#   --valid-from  YYYYMMDDHHMMSSZ, --valid-until YYYYMMDDHHMMSSZ
#                            an explicit validity window (UTC) instead of --days
#   --domains MIN-MAX        DDS domains the documents cover (0-232: every cosim domain)
#   --organization O         the identities' O= (cosim)
#   --scenario FILE          the participants of FILE and what each publishes and subscribes,
#                            from its components and connections (`cosim permissions FILE`);
#                            with no NAME, an identity for each of them
#   --cosim PATH             the cosim binary for --scenario ($COSIM, else build/services/cosim
#                            of this checkout, else cosim on PATH)
# Default names: orchestrator logger motor vehicle terrain cosim-launcher cosim-cli.
#
# Layout written (OUTDIR/private/ holds the CA key: keep it off the machines of the run):
#   OUTDIR/ca.pem                 CA certificate (identity and permissions CA)
#   OUTDIR/private/ca-key.pem     CA private key (only needed to add identities)
#   OUTDIR/governance.xml, governance.p7s
#   OUTDIR/NAME/cert.pem, key.pem, permissions.xml, permissions.p7s
# Run it again on the same OUTDIR to add or re-issue identities with the same CA; the
# governance document is written only when it is missing.
set -euo pipefail

usage() { sed -n '2,29p' "$0" | sed 's/^# \{0,1\}//'; }
die() { echo "make-pki: $*" >&2; exit 2; }

[ $# -ge 1 ] || { usage >&2; exit 2; }
case "$1" in -h|--help) usage; exit 0 ;; -*) die "the first argument must be OUTDIR" ;; esac
out=$1
shift
days=365
valid_from=""
valid_until=""
domain_min=0
domain_max=232
organization=cosim
scenario=""
cosim=${COSIM:-}
names=()
while [ $# -gt 0 ]; do
  case "$1" in
    --days) [ $# -ge 2 ] || die "--days needs a number"; days=$2; shift 2 ;;
    --valid-from) [ $# -ge 2 ] || die "--valid-from needs a time"; valid_from=$2; shift 2 ;;
    --valid-until) [ $# -ge 2 ] || die "--valid-until needs a time"; valid_until=$2; shift 2 ;;
    --domains) [ $# -ge 2 ] || die "--domains needs MIN-MAX"
      [[ $2 =~ ^([0-9]+)-([0-9]+)$ ]] || die "--domains must be MIN-MAX, got $2"
      domain_min=${BASH_REMATCH[1]}; domain_max=${BASH_REMATCH[2]}; shift 2 ;;
    --organization) [ $# -ge 2 ] || die "--organization needs a name"; organization=$2; shift 2 ;;
    --scenario) [ $# -ge 2 ] || die "--scenario needs a file"; scenario=$2; shift 2 ;;
    --cosim) [ $# -ge 2 ] || die "--cosim needs a path"; cosim=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    -*) die "unknown option $1" ;;
    *) names+=("$1"); shift ;;
  esac
done
[[ $days =~ ^[1-9][0-9]*$ ]] || die "--days must be a positive whole number, got $days"
[[ $organization =~ ^[A-Za-z0-9_.-]+$ ]] || die "--organization must be [A-Za-z0-9_.-], got $organization"
if [ -n "$valid_from$valid_until" ]; then
  [[ $valid_from =~ ^[0-9]{14}Z$ && $valid_until =~ ^[0-9]{14}Z$ ]] ||
    die "--valid-from and --valid-until go together, each as YYYYMMDDHHMMSSZ"
  [[ $valid_from < $valid_until ]] || die "--valid-from must be before --valid-until"
fi
# --- A scenario's participants: NAME ROLE PUBLISHED SUBSCRIBED, one per line.
declare -A plan_role=() plan_publish=() plan_subscribe=()
plan_order=()
if [ -n "$scenario" ]; then
  if [ -z "$cosim" ]; then
    here=$(cd "$(dirname "$0")/../.." && pwd)
    if [ -x "$here/build/services/cosim" ]; then cosim=$here/build/services/cosim; else cosim=cosim; fi
  fi
  command -v "$cosim" >/dev/null || die "no cosim binary at '$cosim' for --scenario (give --cosim PATH)"
  mkdir -p "$out"  # a scenario naming OUTDIR as its security.dir loads once it exists
  plan=$("$cosim" permissions "$scenario") || die "cannot read the participants of $scenario"
  while IFS=$'\t' read -r p_name p_role p_publish p_subscribe; do
    [ -n "$p_name" ] || continue
    plan_role[$p_name]=$p_role
    plan_publish[$p_name]=$([ "$p_publish" = - ] || echo "${p_publish//,/ }")
    plan_subscribe[$p_name]=$([ "$p_subscribe" = - ] || echo "${p_subscribe//,/ }")
    plan_order+=("$p_name")
  done <<<"$plan"
  [ ${#names[@]} -gt 0 ] || names=("${plan_order[@]}")
fi
[ ${#names[@]} -gt 0 ] ||
  names=(orchestrator logger motor vehicle terrain cosim-launcher cosim-cli)
command -v openssl >/dev/null || die "openssl is not installed (deploy/setup.sh installs it)"

# --- What each role publishes and subscribes (common/include/cosim/topics.hpp, services/*).
step_topics="vehicle_kinematics motor_state terrain_state vehicle_state"
role_publishes() {
  case "$1" in
    orchestrator) echo "run_control" ;;
    logger) echo "participant_status" ;;
    motor) echo "motor_state participant_status" ;;
    terrain) echo "terrain_state participant_status" ;;
    vehicle) echo "vehicle_kinematics vehicle_state participant_status" ;;
    launcher | cli) echo "" ;;
    replay) echo "$step_topics" ;;
  esac
}
role_subscribes() {
  case "$1" in
    orchestrator | launcher) echo "participant_status" ;;
    logger) echo "$step_topics run_control" ;;
    motor | terrain) echo "vehicle_kinematics run_control" ;;
    vehicle) echo "motor_state terrain_state run_control" ;;
    cli) echo "$step_topics participant_status run_control" ;;
    replay) echo "" ;;
  esac
}
default_role() {
  if [ -n "${plan_role[$1]+x}" ]; then echo "scenario"; return; fi
  case "$1" in
    orchestrator | logger | motor | vehicle | terrain) echo "$1" ;;
    cosim-launcher) echo launcher ;;
    cosim-cli) echo cli ;;
    cosim-replay) echo replay ;;
    *) echo "" ;;
  esac
}

# --- Validate every name before writing anything.
declare -A role_of=()
order=()
for item in "${names[@]}"; do
  name=${item%%:*}
  role=$([ "$item" != "$name" ] && echo "${item#*:}" || default_role "$name")
  [[ $name =~ ^[A-Za-z0-9_-]{1,63}$ ]] || die "participant name must be 1-63 of [A-Za-z0-9_-], got '$name'"
  [ -n "$role" ] || die "no role for '$name': give NAME:ROLE (roles: orchestrator logger motor vehicle terrain launcher cli replay)"
  case "$role" in
    orchestrator | logger | motor | vehicle | terrain | launcher | cli | replay | scenario) ;;
    *) die "unknown role '$role' for '$name' (roles: orchestrator logger motor vehicle terrain launcher cli replay)" ;;
  esac
  [ -z "${role_of[$name]+x}" ] || die "participant '$name' given twice"
  role_of[$name]=$role
  order+=("$name")
done

mkdir -p "$out/private"
chmod 700 "$out/private"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# --- The CA: made once, reused when OUTDIR already holds one.
ca_cert="$out/ca.pem"
ca_key="$out/private/ca-key.pem"
if [ -f "$ca_cert" ] && [ -f "$ca_key" ]; then
  echo "make-pki: using the CA in $ca_cert"
else
  openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$ca_key" 2>/dev/null
  chmod 600 "$ca_key"
  openssl req -new -x509 -key "$ca_key" -out "$ca_cert" -days 3650 -sha256 \
    -subj "/C=XX/O=$organization/CN=$organization CA" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature"
  echo "make-pki: made the CA $ca_cert"
fi

sign() {  # sign IN.xml OUT.p7s: S/MIME clear-signed by the CA, as DDS-Security expects
  openssl smime -sign -in "$1" -text -out "$2" -signer "$ca_cert" -inkey "$ca_key"
}

# --- Governance: discovery, liveliness and every message encrypted; only authenticated,
# permitted participants may join; every topic access-controlled and encrypted.
if [ ! -f "$out/governance.xml" ]; then
  cat >"$out/governance.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_domain_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>$domain_min</min><max>$domain_max</max></id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
  sign "$out/governance.xml" "$out/governance.p7s"
  echo "make-pki: wrote $out/governance.xml and governance.p7s"
fi

# --- The CA database `openssl ca` needs to issue certificates with a chosen validity.
touch "$work/index.txt"
openssl rand -hex 16 >"$work/serial"
cat >"$work/ca.cnf" <<EOF
[ ca ]
default_ca = cosim_ca
[ cosim_ca ]
database = $work/index.txt
new_certs_dir = $work
serial = $work/serial
certificate = $ca_cert
private_key = $ca_key
default_md = sha256
policy = any_subject
email_in_dn = no
unique_subject = no
copy_extensions = none
x509_extensions = identity
[ any_subject ]
countryName = optional
organizationName = optional
commonName = supplied
[ identity ]
basicConstraints = critical, CA:FALSE
keyUsage = critical, digitalSignature, keyAgreement
EOF

iso() {  # YYYYMMDDHHMMSSZ -> YYYY-MM-DDTHH:MM:SS (the permissions' date format)
  echo "${1:0:4}-${1:4:2}-${1:6:2}T${1:8:2}:${1:10:2}:${1:12:2}"
}
if [ -n "$valid_from" ]; then
  from=$valid_from
  until=$valid_until
else
  from=$(date -u -d "-1 hour" +%Y%m%d%H%M%SZ)  # an hour back: clocks of hosts differ
  until=$(date -u -d "+$days days" +%Y%m%d%H%M%SZ)
fi

topics_xml() {  # INDENT TOPIC...: one <topic> element per topic; a step topic also batched,
  local indent=$1 # and in the logger's blocks (<topic>_record, docs/recording.md)
  shift
  for t in "$@"; do
    printf '%s<topic>%s</topic>\n' "$indent" "$t"
    case " $step_topics " in *" $t "*)
      printf '%s<topic>%s_batch</topic>\n' "$indent" "$t"
      printf '%s<topic>%s_record</topic>\n' "$indent" "$t" ;;
    esac
  done
}

for name in "${order[@]}"; do
  role=${role_of[$name]}
  dir="$out/$name"
  mkdir -p "$dir"
  openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$dir/key.pem" 2>/dev/null
  chmod 600 "$dir/key.pem"
  openssl req -new -key "$dir/key.pem" -out "$work/$name.csr" -subj "/C=XX/O=$organization/CN=$name"
  openssl ca -batch -config "$work/ca.cnf" -in "$work/$name.csr" -out "$dir/cert.pem" -notext \
    -startdate "$from" -enddate "$until" 2>"$work/ca.log" ||
    { cat "$work/ca.log" >&2; die "could not issue the certificate of $name"; }
  if [ "$role" = scenario ]; then
    # shellcheck disable=SC2086
    publish=$(topics_xml "            " ${plan_publish[$name]})
    # shellcheck disable=SC2086
    subscribe=$(topics_xml "            " ${plan_subscribe[$name]})
    role="${plan_role[$name]}, from $scenario"
  else
    # shellcheck disable=SC2046
    publish=$(topics_xml "            " $(role_publishes "$role"))
    # shellcheck disable=SC2046
    subscribe=$(topics_xml "            " $(role_subscribes "$role"))
  fi
  {
    cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>CN=$name, O=$organization, C=XX</subject_name>
      <validity>
        <not_before>$(iso "$from")</not_before>
        <not_after>$(iso "$until")</not_after>
      </validity>
EOF
    if [ -n "$publish$subscribe" ]; then
      echo "      <allow_rule>"
      echo "        <domains><id_range><min>$domain_min</min><max>$domain_max</max></id_range></domains>"
      # In any run's partition (its run id) and in the default one (--default-partition).
      partitions='          <partitions><partition>*</partition></partitions>'
      [ -z "$publish" ] || printf '        <publish>\n          <topics>\n%s\n          </topics>\n%s\n        </publish>\n' "$publish" "$partitions"
      [ -z "$subscribe" ] || printf '        <subscribe>\n          <topics>\n%s\n          </topics>\n%s\n        </subscribe>\n' "$subscribe" "$partitions"
      echo "      </allow_rule>"
    fi
    cat <<EOF
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  } >"$dir/permissions.xml"
  sign "$dir/permissions.xml" "$dir/permissions.p7s"
  echo "make-pki: $name (role $role): $dir/{cert.pem,key.pem,permissions.p7s}, valid $(iso "$from") to $(iso "$until") UTC"
done
