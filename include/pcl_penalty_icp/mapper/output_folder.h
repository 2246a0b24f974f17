/**
 * \file output_folder.h
 * \brief One run, one consistent set of outputs: a run writes into a temporary
 *        sibling of its output folder and the finished set replaces the folder as a
 *        whole, so an old map.pcd never sits beside a new summary.txt.
 */
#pragma once

#include <ostream>
#include <string>

namespace pcl_penalty_icp {
namespace mapper {

/** \brief The temporary folder `<out>.tmp-<pid>` of a run and its final place `<out>`.
 *
 * The constructor refuses (std::runtime_error naming both paths) an `<out>` that is
 * an existing non-folder, the dataset or inside it, a folder holding the dataset, the
 * working folder or one of its parents, or a folder holding anything but a previous
 * run's outputs (so a run never deletes files it did not write). It removes what
 * killed runs left: `<out>.tmp-<pid>` folders whose process is gone and the
 * temporary files of interrupted atomic writes inside `<out>`, saying so on `log`.
 * commit() swaps the temporary folder into place (one atomic exchange where the
 * filesystem supports it) and deletes the old set; without commit() the destructor
 * removes the temporary folder and `<out>` is untouched. */
class OutputFolder
{
public:
  /** \brief `dataset` may be empty (nothing to protect yet, e.g. simulated later
   * into path()). */
  OutputFolder(const std::string& out, const std::string& dataset, std::ostream& log);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  /** \brief Where the run writes: the temporary folder (created, empty). */
  const std::string&
  path() const
  {
    return tmp_;
  }
  /** \brief Where the outputs land on commit(). */
  const std::string&
  finalPath() const
  {
    return out_;
  }

  /** \brief Replaces `<out>` by the temporary folder. Throws std::runtime_error
   * naming both when the rename fails (the temporary folder is then kept). */
  void commit();

  /** \brief True for the names a run writes into its folder (map.pcd,
   * trajectory.tum, scans.csv, summary.txt, a simulated sim_* dataset, bench_real's
   * bench_real.csv|md and real_* folders) and the
   * temporary files of their atomic writes. */
  static bool isOutputName(const std::string& name);

private:
  std::string out_, tmp_;
  bool committed_ = false;
};

} // namespace mapper
} // namespace pcl_penalty_icp
