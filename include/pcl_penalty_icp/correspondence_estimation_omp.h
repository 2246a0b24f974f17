/**
 * \file correspondence_estimation_omp.h
 * \brief pcl::registration::CorrespondenceEstimation with the nearest-neighbour
 *        queries spread over OpenMP threads (same result, same order).
 */
#pragma once

#include <pcl/registration/correspondence_estimation.h>

namespace pcl_penalty_icp {

/** \brief Drop-in parallel version of
 * CorrespondenceEstimation::determineCorrespondences (reciprocal correspondences are
 * inherited unchanged). Non-finite source points get no correspondence. */
template <typename PointSource, typename PointTarget, typename Scalar = float>
class CorrespondenceEstimationOMP
: public pcl::registration::CorrespondenceEstimation<PointSource, PointTarget, Scalar>
{
public:
  using Ptr
      = pcl::shared_ptr<CorrespondenceEstimationOMP<PointSource, PointTarget, Scalar>>;
  using Base
      = pcl::registration::CorrespondenceEstimation<PointSource, PointTarget, Scalar>;
  using Base::indices_;
  using Base::initCompute;
  using Base::input_;
  using Base::tree_;
  using pcl::PCLBase<PointSource>::deinitCompute;

  CorrespondenceEstimationOMP()
  {
    Base::corr_name_ = "CorrespondenceEstimationOMP";
  }

  void
  determineCorrespondences(pcl::Correspondences& correspondences,
                           double max_distance) override
  {
    if (!initCompute())
      return;
    const double max_dist_sqr = max_distance * max_distance;
    const auto n = static_cast<std::ptrdiff_t>(indices_->size());
    std::vector<pcl::Correspondence> found(n);
    std::vector<char> ok(n, 0);
#pragma omp parallel
    {
      pcl::Indices index(1);
      std::vector<float> distance(1);
      PointTarget pt;
#pragma omp for schedule(dynamic, 512)
      for (std::ptrdiff_t i = 0; i < n; ++i) {
        const auto idx = (*indices_)[i];
        const PointSource& ps = (*input_)[idx];
        if (!std::isfinite(ps.x) || !std::isfinite(ps.y) || !std::isfinite(ps.z))
          continue;
        pcl::copyPoint(ps, pt);
        if (tree_->nearestKSearch(pt, 1, index, distance) < 1
            || distance[0] > max_dist_sqr)
          continue;
        found[i] = pcl::Correspondence(idx, index[0], distance[0]);
        ok[i] = 1;
      }
    }
    correspondences.clear();
    correspondences.reserve(n);
    for (std::ptrdiff_t i = 0; i < n; ++i)
      if (ok[i])
        correspondences.push_back(found[i]);
    deinitCompute();
  }

  typename pcl::registration::
      CorrespondenceEstimationBase<PointSource, PointTarget, Scalar>::Ptr
      clone() const override
  {
    return pcl::make_shared<CorrespondenceEstimationOMP>(*this);
  }
};

} // namespace pcl_penalty_icp
