#!/usr/bin/env bash
# Bad configs and folders for cases_cli.cmake.  make_inputs_cli.sh IN_DIR SHARED_DATA_DIR
set -euo pipefail
in=$1
