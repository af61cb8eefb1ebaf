# Sourced by bench/*/run.sh: finds the peer harness ../shared/peers/$1 (or
# $LEPP_SHARED/peers/$1) and sets SRC to it. A user's clone has no ../shared:
# then the benchmark says so loudly and exits 0, unless LEPP_REQUIRE_SHARED=1.
SHARED="${LEPP_SHARED:-../shared}"
SRC="$SHARED/peers/$1"
if [ ! -d "$SRC" ]; then
  echo "################################################################" >&2
  if [ "${LEPP_REQUIRE_SHARED:-0}" = 1 ]; then
    echo "ERROR: $SRC not found and LEPP_REQUIRE_SHARED=1" >&2
    echo "################################################################" >&2
    exit 1
  fi
  echo "SKIPPED: $SRC not found (set LEPP_SHARED to the shared dir)" >&2
  echo "################################################################" >&2
  exit 0
fi
