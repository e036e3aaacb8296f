#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "wayword/core/status.h"
#include "wayword/smoother/dataset.h"
#include "wayword/smoother/incremental_smoother.h"

namespace wayword::smoother {

/*
 * DatasetSolver: feeds a SLAM dataset (dataset.h) into an IncrementalSmoother the
 * way a robot would receive it: measurements in file order, each new pose or
 * landmark created when first measured, starting from the current estimate of the
 * pose it is measured from. The first pose is held by a strong prior (the gauge).
 *
 * Thread contract: thread-bound. Ownership: keeps a reference to the dataset, which
 * must outlive it; owns the smoother.
 */
class DatasetSolver
{
public:
	/* Capacities sized from the dataset; `nonzeros` 0 picks a size for the dataset. */
	static SmootherCapacities capacitiesFor(const Dataset &dataset, std::size_t nonzeros = 0);

	explicit DatasetSolver(const Dataset &dataset, const SmootherOptions &options = {}, std::size_t nonzeros = 0);

	/* Adds the measurements [added(), end) as factors (and their new variables). */
	Status addMeasurements(std::size_t end);
	std::size_t added() const { return added_; }

	IncrementalSmoother &smoother() { return smoother_; }
	const IncrementalSmoother &smoother() const { return smoother_; }

	/* The dataset's chi2 (its measurements only, not the gauge prior) at the current estimate. */
	double chi2() const;

	int poseVariable(int pose) const { return poseVariable_[static_cast<std::size_t>(pose)]; }
	int landmarkVariable(int landmark) const { return landmarkVariable_[static_cast<std::size_t>(landmark)]; }

	/*
	 * Writes the estimate as g2o vertices: VERTEX_SE2 / VERTEX_SE3:QUAT for poses,
	 * VERTEX_XY / VERTEX_TRACKXYZ for landmarks, numbered after the highest pose id.
	 */
	Status writeG2o(const std::string &path) const;

private:
	Expected<int> poseFor(int pose, const Value &initial);

	const Dataset &dataset_;
	IncrementalSmoother smoother_;
	std::vector<int> poseVariable_, landmarkVariable_;
	std::vector<const Value *> vertex_;
	std::size_t added_ = 0;
	int firstFactor_ = 0;
};

} /* namespace wayword::smoother */
