# Sourced by the tests that read ../shared/data: require_data DIR... returns when every DIR
# exists, else fails in CI (exit 1) and skips elsewhere (exit 77, ctest's SKIP_RETURN_CODE).
require_data() {
  local dir
  for dir in "$@"; do
    [ -d "$dir" ] && continue
    if [ "${CI:-}" != "" ] && [ "${CI:-}" != "false" ] && [ "${CI:-}" != "0" ]; then
      echo "FAIL: reference data missing in CI: $dir" >&2; exit 1
    fi
    echo "SKIP: reference data not found at $dir"; exit 77
  done
}
