/**
 * \file correspondence_estimation_omp.h
 * \brief pcl::registration::CorrespondenceEstimation with the nearest-neighbour
 *        queries answered a block at a time by a BatchSearch and spread over OpenMP
 *        threads (same result, same order).
 */
#pragma once

#include <pcl_penalty_icp/search/batch_kd_tree.h>
#include <pcl_penalty_icp/search/search_method_batch.h>

#include <pcl/registration/correspondence_estimation.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace pcl_penalty_icp {

/** \brief Drop-in parallel version of
 * CorrespondenceEstimation::determineCorrespondences (reciprocal correspondences are
 * inherited unchanged). Non-finite source points get no correspondence.
 *
 * The queries go to one BatchSearch of the target, chosen once per target: the one
 * given with setBatchSearch() while it is built on the current target; else a search
 * method handed over with setSearchMethodTarget(tree, true), one query at a time; else
 * a BatchKdTree built here. */
template <typename PointSource, typename PointTarget, typename Scalar = float>
class CorrespondenceEstimationOMP
: public pcl::registration::CorrespondenceEstimation<PointSource, PointTarget, Scalar>
{
public:
  using Ptr
      = pcl::shared_ptr<CorrespondenceEstimationOMP<PointSource, PointTarget, Scalar>>;
  using Base
      = pcl::registration::CorrespondenceEstimation<PointSource, PointTarget, Scalar>;
  using Search = BatchSearch<PointTarget>;
  using Base::force_no_recompute_;
  using Base::indices_;
  using Base::input_;
  using Base::target_;
  using Base::tree_;
  using pcl::PCLBase<PointSource>::deinitCompute;

  CorrespondenceEstimationOMP()
  {
    Base::corr_name_ = "CorrespondenceEstimationOMP";
  }

  /** \brief A search to use while it is built on the current target (it takes
   * precedence over the search method); null drops it. */
  void
  setBatchSearch(const typename Search::ConstPtr& search)
  {
    given_ = search;
  }

  void determineCorrespondences(pcl::Correspondences& correspondences,
                                double max_distance) override;

  typename pcl::registration::
      CorrespondenceEstimationBase<PointSource, PointTarget, Scalar>::Ptr
      clone() const override
  {
    return pcl::make_shared<CorrespondenceEstimationOMP>(*this);
  }

private:
  /** \brief The search of the current target (see the class comment). */
  typename Search::ConstPtr targetSearch();

  typename Search::ConstPtr given_;
  typename BatchKdTree<PointTarget>::ConstPtr own_; ///< built here, per target
};

} // namespace pcl_penalty_icp

#include <pcl_penalty_icp/impl/correspondence_estimation_omp.hpp>
