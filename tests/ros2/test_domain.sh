# Sourced by the DDS shell tests: sets `domain` to a DDS domain of 150-229 that no other test
# process on this host is using, as test_domain.hpp does for 100-149. A domain taken from the
# process id alone can be the one another test running beside it took; each domain has a lock
# file, and the first one whose lock this shell gets is its own. The lock is held on fd 9, which
# the node and the simulator inherit, for as long as any of them runs.
pick_test_domain() {
  local start=$(( $$ % 80 )) i d
  for (( i = 0; i < 80; i++ )); do
    d=$(( 150 + (start + i) % 80 ))
    exec 9> "${TMPDIR:-/tmp}/stepaside-test-dds-domain-$d.lock" || continue
    if flock -n 9; then
      domain=$d
      return 0
    fi
  done
  echo "no free DDS test domain in 150-229" >&2
  exit 1
}
pick_test_domain
