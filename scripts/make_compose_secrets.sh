#!/usr/bin/env bash
# Writes fresh random secrets for deploy/docker-compose.yml into DIR (default: deploy/secrets/,
# which git ignores). Run it once before the first `docker-compose up`; deploy/secrets/README.md
# says what each file is and how to rotate it.
#
#   scripts/make_compose_secrets.sh [DIR]
#
#   tokens          `token tenant` lines, the replicas' --auth_tokens_file (one tenant: client)
#   client_token    the token of tenant client, the vts-client job's --token_file
#   redis_password  Redis's requirepass (48 hex digits)
#   session_store   redis://:PASSWORD@redis:6379, the replicas' --session_store_file
#
# It refuses to overwrite an existing file, so a running fleet's secrets are never replaced by
# accident. DIR is made 0700 (other users of the host cannot read it); the files are 0644 because
# compose bind-mounts them as they are and the containers' users (vts, uid 10001; redis, uid 999)
# must read them.
set -euo pipefail
dir=${1:-"$(cd "$(dirname "$0")/.." && pwd)/deploy/secrets"}
files=(tokens client_token redis_password session_store)
for f in "${files[@]}"; do
  if [[ -e "$dir/$f" ]]; then
    echo "make_compose_secrets: $dir/$f exists; remove it first to replace it" >&2
    exit 1
  fi
done
mkdir -p "$dir"
chmod 700 "$dir"
random_hex() { head -c "$1" /dev/urandom | od -An -tx1 -v | tr -d ' \n'; }
token=$(random_hex 24)
password=$(random_hex 24)
umask 022
write() {  # name content: written under a temporary name, then renamed
  printf '%s\n' "$2" > "$dir/.$1.tmp"
  chmod 644 "$dir/.$1.tmp"
  mv "$dir/.$1.tmp" "$dir/$1"
}
write tokens "# token tenant [max_sessions]: one line per token (docs/service.md, Tenants)
$token client"
write client_token "$token"
write redis_password "$password"
write session_store "redis://:$password@redis:6379"
echo "make_compose_secrets: wrote ${files[*]} in $dir"
