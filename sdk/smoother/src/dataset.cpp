#include "wayword/smoother/dataset.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

namespace wayword::smoother {

namespace {

struct Line {
	std::vector<std::string> fields;
	int number = 0;
};

bool parseNumber(const std::string &text, double &out)
{
	const char *first = text.data();
	if (!text.empty() && text[0] == '+')
		++first;
	const auto [end, ec] = std::from_chars(first, text.data() + text.size(), out);
	return ec == std::errc() && end == text.data() + text.size() && std::isfinite(out);
}

bool parseId(const std::string &text, int &out)
{
	const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
	return ec == std::errc() && end == text.data() + text.size() && out >= 0;
}

class Reader
{
public:
	Reader(std::string path, NoiseConvention noise) : path_(std::move(path)), noise_(noise) {}

	Status error(int line, const std::string &what) const
	{
		return makeError(StatusCode::kParseError, path_, ":", line, ": ", what);
	}

	/* Numbers from field `first` on; count must match. */
	Status numbers(const Line &line, std::size_t first, std::size_t count, std::vector<double> &out) const
	{
		if (line.fields.size() != first + count)
			return error(line.number, detail::concat(line.fields[0], " needs ", first + count - 1, " values, found ",
								 line.fields.size() - 1));
		out.resize(count);
		for (std::size_t i = 0; i < count; ++i)
			if (!parseNumber(line.fields[first + i], out[i]))
				return error(line.number, "'" + line.fields[first + i] + "' is not a finite number");
		return Status::ok();
	}

	Status ids(const Line &line, int &a, int &b) const
	{
		if (line.fields.size() < 3 || !parseId(line.fields[1], a) || !parseId(line.fields[2], b))
			return error(line.number, line.fields[0] + " needs two non-negative integer ids");
		return Status::ok();
	}

	/* Upper-triangular values (row-major) to R with Omega = R^T R. */
	Status noise(const Line &line, const double *upper, int dimension, NoiseConvention convention,
		     Eigen::Matrix<double, 6, 6> &R) const
	{
		Eigen::MatrixXd M = Eigen::MatrixXd::Zero(dimension, dimension);
		int k = 0;
		for (int r = 0; r < dimension; ++r)
			for (int c = r; c < dimension; ++c)
				M(r, c) = upper[k++];
		R.setZero();
		if (convention == NoiseConvention::kSqrtInformation) {
			for (int i = 0; i < dimension; ++i)
				if (!(M(i, i) > 0.0))
					return error(line.number, "square-root information has a non-positive diagonal");
			R.topLeftCorner(dimension, dimension) = M;
			return Status::ok();
		}
		Eigen::MatrixXd S = M.selfadjointView<Eigen::Upper>();
		if (convention == NoiseConvention::kCovariance) {
			Eigen::LLT<Eigen::MatrixXd> covariance(S);
			if (covariance.info() != Eigen::Success)
				return error(line.number, "covariance is not positive definite");
			S = covariance.solve(Eigen::MatrixXd::Identity(dimension, dimension));
		}
		Eigen::LLT<Eigen::MatrixXd> information(S);
		if (information.info() != Eigen::Success)
			return error(line.number, "information matrix is not positive definite");
		R.topLeftCorner(dimension, dimension) = information.matrixU();
		return Status::ok();
	}

	/*
	 * Time order: a measurement must touch a pose that is already known; the first
	 * one's origin is known by definition. Ids may have gaps (Victoria Park numbers
	 * poses and landmarks from one counter).
	 */
	Status reachable(const Line &line, int from, int to, Dataset &dataset)
	{
		if (!dataset.initial_poses.empty()) {
			/* g2o files declare their vertices first; edges may then name any of them. */
			if (known_.empty())
				for (const auto &[id, value] : dataset.initial_poses)
					mark(id, dataset);
			for (int pose : {from, to})
				if (pose >= 0 && !isKnown(pose))
					return error(line.number, detail::concat("edge names pose ", pose, ", which has no VERTEX line"));
			return Status::ok();
		}
		if (known_.empty())
			mark(from, dataset);
		if (!isKnown(from) && (to < 0 || !isKnown(to)))
			return error(line.number, detail::concat("pose ", from, " is measured before any measurement reaches it",
								 " (measurements must arrive in time order)"));
		mark(from, dataset);
		if (to >= 0)
			mark(to, dataset);
		return Status::ok();
	}

	NoiseConvention convention(NoiseConvention fileDefault) const
	{
		return noise_ == NoiseConvention::kAuto ? fileDefault : noise_;
	}

	const std::string &path() const { return path_; }

private:
	bool isKnown(int pose) const { return static_cast<std::size_t>(pose) < known_.size() && known_[static_cast<std::size_t>(pose)]; }
	void mark(int pose, Dataset &dataset)
	{
		if (static_cast<std::size_t>(pose) >= known_.size())
			known_.resize(static_cast<std::size_t>(pose) + 1, false);
		if (!known_[static_cast<std::size_t>(pose)])
			++dataset.used_poses;
		known_[static_cast<std::size_t>(pose)] = true;
		dataset.pose_count = std::max(dataset.pose_count, pose + 1);
	}

	std::string path_;
	NoiseConvention noise_;
	std::vector<bool> known_;
};

} /* namespace */

Expected<Dataset> readDataset(const std::string &path, NoiseConvention noiseConvention)
{
	std::ifstream in(path);
	if (!in)
		return makeError(StatusCode::kNotFound, path, ": cannot open dataset");
	Reader reader(path, noiseConvention);
	Dataset dataset;
	dataset.path = path;
	bool sawIsam = false, sawG2o = false;

	std::string text;
	Line line;
	while (std::getline(in, text)) {
		++line.number;
		std::istringstream words(text);
		line.fields.clear();
		for (std::string word; words >> word;)
			line.fields.push_back(word);
		if (line.fields.empty() || line.fields[0][0] == '#')
			continue;
		const std::string &tag = line.fields[0];
		std::vector<double> v;
		Measurement m;
		m.line = line.number;
		if (tag == "ODOMETRY" || tag == "EDGE2" || tag == "EDGE_SE2") {
			const bool g2o = tag == "EDGE_SE2";
			(g2o ? sawG2o : sawIsam) = true;
			WAYWORD_RETURN_IF_ERROR(reader.ids(line, m.from, m.to));
			WAYWORD_RETURN_IF_ERROR(reader.numbers(line, 3, 9, v));
			WAYWORD_RETURN_IF_ERROR(reader.reachable(line, m.from, m.to, dataset));
			m.kind = MeasurementKind::kPose2Between;
			m.z.head<3>() << v[0], v[1], v[2];
			WAYWORD_RETURN_IF_ERROR(reader.noise(line, v.data() + 3, 3,
							     reader.convention(g2o ? NoiseConvention::kInformation
										   : NoiseConvention::kSqrtInformation),
							     m.sqrt_information));
		} else if (tag == "LANDMARK") {
			sawIsam = true;
			WAYWORD_RETURN_IF_ERROR(reader.ids(line, m.from, m.to));
			WAYWORD_RETURN_IF_ERROR(reader.numbers(line, 3, 5, v));
			WAYWORD_RETURN_IF_ERROR(reader.reachable(line, m.from, -1, dataset));
			m.kind = MeasurementKind::kPoint2InPose;
			m.z.head<2>() << v[0], v[1];
			WAYWORD_RETURN_IF_ERROR(reader.noise(line, v.data() + 2, 2, reader.convention(NoiseConvention::kSqrtInformation),
							     m.sqrt_information));
			dataset.landmark_count = std::max(dataset.landmark_count, m.to + 1);
		} else if (tag == "EDGE3" || tag == "EDGE_SE3:QUAT") {
			const bool g2o = tag == "EDGE_SE3:QUAT";
			(g2o ? sawG2o : sawIsam) = true;
			dataset.three_d = true;
			WAYWORD_RETURN_IF_ERROR(reader.ids(line, m.from, m.to));
			WAYWORD_RETURN_IF_ERROR(reader.numbers(line, 3, g2o ? 28 : 27, v));
			WAYWORD_RETURN_IF_ERROR(reader.reachable(line, m.from, m.to, dataset));
			m.kind = MeasurementKind::kPose3Between;
			if (g2o) {
				const Eigen::Vector4d q(v[3], v[4], v[5], v[6]);
				if (std::abs(q.norm() - 1.0) > 1e-3)
					return reader.error(line.number, "quaternion is not of unit norm");
				m.z << v[0], v[1], v[2], v[3], v[4], v[5], v[6];
			} else {
				/* iSAM: x y z roll pitch yaw. */
				const Eigen::Quaterniond q = Eigen::AngleAxisd(v[5], Eigen::Vector3d::UnitZ()) *
							     Eigen::AngleAxisd(v[4], Eigen::Vector3d::UnitY()) *
							     Eigen::AngleAxisd(v[3], Eigen::Vector3d::UnitX());
				m.z << v[0], v[1], v[2], q.x(), q.y(), q.z(), q.w();
			}
			WAYWORD_RETURN_IF_ERROR(reader.noise(line, v.data() + (g2o ? 7 : 6), 6,
							     reader.convention(g2o ? NoiseConvention::kInformation
										   : NoiseConvention::kSqrtInformation),
							     m.sqrt_information));
		} else if (tag == "POINT3") {
			sawIsam = true;
			dataset.three_d = true;
			WAYWORD_RETURN_IF_ERROR(reader.ids(line, m.from, m.to));
			WAYWORD_RETURN_IF_ERROR(reader.numbers(line, 3, 9, v));
			WAYWORD_RETURN_IF_ERROR(reader.reachable(line, m.from, -1, dataset));
			m.kind = MeasurementKind::kPoint3InPose;
			m.z.head<3>() << v[0], v[1], v[2];
			WAYWORD_RETURN_IF_ERROR(reader.noise(line, v.data() + 3, 3, reader.convention(NoiseConvention::kSqrtInformation),
							     m.sqrt_information));
			dataset.landmark_count = std::max(dataset.landmark_count, m.to + 1);
		} else if (tag == "VERTEX_SE2" || tag == "VERTEX_SE3:QUAT") {
			sawG2o = true;
			int id = 0;
			if (line.fields.size() < 2 || !parseId(line.fields[1], id))
				return reader.error(line.number, tag + " needs a non-negative integer id");
			const bool three = tag == "VERTEX_SE3:QUAT";
			WAYWORD_RETURN_IF_ERROR(reader.numbers(line, 2, three ? 7 : 3, v));
			Eigen::Matrix<double, 7, 1> value = Eigen::Matrix<double, 7, 1>::Zero();
			for (std::size_t i = 0; i < v.size(); ++i)
				value[static_cast<long>(i)] = v[i];
			dataset.initial_poses.emplace_back(id, value);
			dataset.three_d = dataset.three_d || three;
			continue;
		} else if (tag == "FIX") {
			continue; /* g2o gauge hint: the solver fixes the first pose anyway */
		} else {
			return reader.error(line.number, "unknown record '" + tag + "'");
		}
		dataset.measurements.push_back(m);
	}
	if (in.bad())
		return makeError(StatusCode::kIoError, path, ": read failed");
	if (sawIsam && sawG2o)
		return makeError(StatusCode::kParseError, path, ": mixes iSAM and g2o records");
	if (dataset.measurements.empty())
		return makeError(StatusCode::kParseError, path, ": no measurements");
	return dataset;
}

std::vector<std::size_t> poseSteps(const Dataset &dataset)
{
	std::vector<std::size_t> ends;
	const std::size_t total = dataset.measurements.size();
	std::vector<bool> seen(static_cast<std::size_t>(dataset.pose_count), false);
	auto mark = [&seen](const Measurement &m) {
		seen[static_cast<std::size_t>(m.from)] = true;
		if (m.kind == MeasurementKind::kPose2Between || m.kind == MeasurementKind::kPose3Between)
			seen[static_cast<std::size_t>(m.to)] = true;
	};
	if (total == 0)
		return ends;
	mark(dataset.measurements[0]);
	for (std::size_t k = 1; k < total; ++k) {
		const Measurement &m = dataset.measurements[k];
		const bool between = m.kind == MeasurementKind::kPose2Between || m.kind == MeasurementKind::kPose3Between;
		/* A step ends where the next measurement brings a pose not seen before. */
		if (between && (!seen[static_cast<std::size_t>(m.to)] || !seen[static_cast<std::size_t>(m.from)]))
			ends.push_back(k);
		mark(m);
	}
	ends.push_back(total);
	return ends;
}

} /* namespace wayword::smoother */
