#!/usr/bin/env bash
# Bad files for cases_files.cmake.  make_inputs_files.sh IN_DIR SHARED_DATA_DIR
set -euo pipefail
in=$1
