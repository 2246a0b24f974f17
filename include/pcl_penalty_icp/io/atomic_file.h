/**
 * \file atomic_file.h
 * \brief Atomic file writes: write a temporary file beside the target, then rename.
 */
#pragma once

#include <functional>
#include <string>

namespace pcl_penalty_icp {
namespace io {

/** \brief Calls `write(tmp_path)` to produce the file at a temporary path in the same
 * folder, then renames it onto `path`. If `write` throws or the rename fails, the
 * temporary file is removed and std::runtime_error names `path`; `path` is untouched. */
void
writeFileAtomically(const std::string& path,
                    const std::function<void(const std::string& tmp_path)>& write);

/** \brief Writes `text` to `path` atomically. */
void
writeTextAtomically(const std::string& path, const std::string& text);

} // namespace io
} // namespace pcl_penalty_icp
