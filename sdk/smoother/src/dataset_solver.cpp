#include "wayword/smoother/dataset_solver.h"

#include <algorithm>
#include <cmath>
#include <fstream>

namespace wayword::smoother {

namespace {

constexpr double kGaugeSqrtInformation = 1e6;

Value compose(bool three_d, const Value &a, const Value &z)
{
	if (three_d) {
		const Eigen::Quaterniond qa = rotationOf(a);
		return pose3Value(translationOf(a) + qa * translationOf(z), qa * rotationOf(z));
	}
	const double c = std::cos(a[2]), s = std::sin(a[2]);
	return pose2Value(a[0] + c * z[0] - s * z[1], a[1] + s * z[0] + c * z[1], a[2] + z[2]);
}

Value inverse(bool three_d, const Value &z)
{
	if (three_d) {
		const Eigen::Quaterniond qi = rotationOf(z).conjugate();
		return pose3Value(-(qi * translationOf(z)), qi);
	}
	const double c = std::cos(z[2]), s = std::sin(z[2]);
	return pose2Value(-(c * z[0] + s * z[1]), -(-s * z[0] + c * z[1]), -z[2]);
}

Value pointFrom(bool three_d, const Value &pose, const Value &z)
{
	if (three_d)
		return point3Value(translationOf(pose) + rotationOf(pose) * z.head<3>());
	const double c = std::cos(pose[2]), s = std::sin(pose[2]);
	return point2Value({pose[0] + c * z[0] - s * z[1], pose[1] + s * z[0] + c * z[1]});
}

} /* namespace */

SmootherCapacities DatasetSolver::capacitiesFor(const Dataset &dataset, std::size_t nonzeros)
{
	SmootherCapacities c;
	/* Landmark ids may be sparse (Victoria Park numbers poses and trees from one counter). */
	std::vector<bool> seen(static_cast<std::size_t>(dataset.landmark_count), false);
	int landmarks = 0;
	for (const Measurement &m : dataset.measurements)
		if ((m.kind == MeasurementKind::kPoint2InPose || m.kind == MeasurementKind::kPoint3InPose) &&
		    !seen[static_cast<std::size_t>(m.to)]) {
			seen[static_cast<std::size_t>(m.to)] = true;
			++landmarks;
		}
	c.variables = std::max(1, dataset.used_poses + landmarks);
	c.factors = static_cast<int>(dataset.measurements.size()) + 1;
	/*
	 * R of a pose graph with loops fills in to tens of blocks per row after AMD; the
	 * arena also holds rows rewritten since the last compaction.
	 */
	const std::size_t dim = dataset.three_d ? 6 : 3;
	c.nonzeros = nonzeros > 0 ? nonzeros : std::max<std::size_t>(std::size_t{1} << 20, 32 * dim * dim * static_cast<std::size_t>(c.variables));
	c.front_width = 6000;
	c.step_rows = 120;
	return c;
}

DatasetSolver::DatasetSolver(const Dataset &dataset, const SmootherOptions &options, std::size_t nonzeros)
	: dataset_(dataset), smoother_(capacitiesFor(dataset, nonzeros), options)
{
	poseVariable_.assign(static_cast<std::size_t>(dataset.pose_count), -1);
	landmarkVariable_.assign(static_cast<std::size_t>(dataset.landmark_count), -1);
	vertex_.assign(static_cast<std::size_t>(dataset.pose_count), nullptr);
	for (const auto &[id, value] : dataset.initial_poses)
		if (id < dataset.pose_count)
			vertex_[static_cast<std::size_t>(id)] = &value;
}

Expected<int> DatasetSolver::poseFor(int pose, const Value &initial)
{
	int &v = poseVariable_[static_cast<std::size_t>(pose)];
	if (v < 0) {
		Expected<int> created = smoother_.addVariable(dataset_.three_d ? VariableType::kPose3 : VariableType::kPose2, initial);
		if (!created)
			return created;
		v = *created;
	}
	return v;
}

Status DatasetSolver::addMeasurements(std::size_t end)
{
	end = std::min(end, dataset_.measurements.size());
	const bool three = dataset_.three_d;
	const VariableType poseType = three ? VariableType::kPose3 : VariableType::kPose2;
	auto origin = [&](int pose) {
		if (const Value *vertex = vertex_[static_cast<std::size_t>(pose)])
			return three ? pose3Value(translationOf(*vertex), rotationOf(*vertex)) : pose2Value((*vertex)[0], (*vertex)[1], (*vertex)[2]);
		return three ? pose3Value(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity()) : pose2Value(0, 0, 0);
	};
	for (; added_ < end; ++added_) {
		const Measurement &m = dataset_.measurements[added_];
		auto context = [&](Status status) {
			return status.prepend(wayword::detail::concat(dataset_.path, ":", m.line));
		};
		if (added_ == 0) {
			/* The gauge: the first pose is held where it starts. */
			Expected<int> first = poseFor(m.from, origin(m.from));
			if (!first)
				return context(first.status());
			Eigen::Matrix<double, 6, 6> R = Eigen::Matrix<double, 6, 6>::Identity() * kGaugeSqrtInformation;
			Expected<int> prior = smoother_.addFactor(priorFactor(*first, poseType, smoother_.value(*first), R));
			if (!prior)
				return context(prior.status());
			firstFactor_ = *prior + 1;
		}
		const bool between = m.kind == MeasurementKind::kPose2Between || m.kind == MeasurementKind::kPose3Between;
		int a = poseVariable_[static_cast<std::size_t>(m.from)];
		Factor factor;
		if (between) {
			int b = poseVariable_[static_cast<std::size_t>(m.to)];
			if (a < 0 && b < 0) {
				Expected<int> created = poseFor(m.from, origin(m.from));
				if (!created)
					return context(created.status());
				a = *created;
			}
			if (b < 0) {
				Expected<int> created = poseFor(m.to, compose(three, smoother_.value(a), m.z));
				if (!created)
					return context(created.status());
				b = *created;
			} else if (a < 0) {
				Expected<int> created = poseFor(m.from, compose(three, smoother_.value(b), inverse(three, m.z)));
				if (!created)
					return context(created.status());
				a = *created;
			}
			factor = betweenFactor(three ? FactorKind::kBetweenPose3 : FactorKind::kBetweenPose2, a, b, m.z, m.sqrt_information);
		} else {
			if (a < 0)
				return makeError(StatusCode::kInvalidArgument, dataset_.path, ":", m.line, ": landmark measured from pose ",
						 m.from, " before any measurement reaches that pose");
			int &l = landmarkVariable_[static_cast<std::size_t>(m.to)];
			if (l < 0) {
				Expected<int> created = smoother_.addVariable(three ? VariableType::kPoint3 : VariableType::kPoint2,
									      pointFrom(three, smoother_.value(a), m.z));
				if (!created)
					return context(created.status());
				l = *created;
			}
			factor = pointFactor(three ? FactorKind::kPointInPose3 : FactorKind::kPointInPose2, a, l, m.z, m.sqrt_information);
		}
		Expected<int> id = smoother_.addFactor(factor);
		if (!id)
			return context(id.status());
	}
	return Status::ok();
}

double DatasetSolver::chi2() const
{
	return smoother_.chi2(firstFactor_);
}

Status DatasetSolver::writeG2o(const std::string &path) const
{
	std::ofstream out(path);
	if (!out)
		return makeError(StatusCode::kIoError, path, ": cannot write");
	out.precision(17);
	const bool three = dataset_.three_d;
	for (std::size_t pose = 0; pose < poseVariable_.size(); ++pose) {
		const int v = poseVariable_[pose];
		if (v < 0)
			continue;
		const Value &x = smoother_.value(v);
		if (three)
			out << "VERTEX_SE3:QUAT " << pose << ' ' << x[0] << ' ' << x[1] << ' ' << x[2] << ' ' << x[3] << ' ' << x[4]
			    << ' ' << x[5] << ' ' << x[6] << '\n';
		else
			out << "VERTEX_SE2 " << pose << ' ' << x[0] << ' ' << x[1] << ' ' << x[2] << '\n';
	}
	/* Landmarks after the poses, numbered on from the highest pose id, as g2o has one namespace. */
	for (std::size_t l = 0; l < landmarkVariable_.size(); ++l) {
		const int v = landmarkVariable_[l];
		if (v < 0)
			continue;
		const Value &x = smoother_.value(v);
		const std::size_t id = poseVariable_.size() + l;
		if (three)
			out << "VERTEX_TRACKXYZ " << id << ' ' << x[0] << ' ' << x[1] << ' ' << x[2] << '\n';
		else
			out << "VERTEX_XY " << id << ' ' << x[0] << ' ' << x[1] << '\n';
	}
	if (!out)
		return makeError(StatusCode::kIoError, path, ": write failed");
	return Status::ok();
}

} /* namespace wayword::smoother */
