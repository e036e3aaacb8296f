#include "wayword/hal/calibration.h"

#include <cmath>
#include <filesystem>

#include <opencv2/core.hpp>

namespace wayword::hal {

Transform4 identityTransform()
{
	return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
}

namespace {

/* Reads keys of one FileStorage, turning every problem into a message with the key. */
class CalibrationKeys
{
public:
	CalibrationKeys(const cv::FileStorage &fs, std::string file) : fs_(fs), file_(std::move(file)) {}

	Status error(const std::string &key, const std::string &what) const
	{
		return makeError(StatusCode::kParseError, file_, ": key '", key, "' ", what);
	}

	Status readInt(const char *section, const char *name, int min, int max, int &out) const
	{
		const std::string key = std::string(section) + "." + name;
		cv::FileNode node = fs_[section][name];
		if (node.empty() || node.isNone())
			return error(key, "is missing");
		if (!node.isInt())
			return error(key, "must be an integer");
		const int value = static_cast<int>(node);
		if (value < min || value > max)
			return error(key, detail::concat("is ", value, ", outside ", min, "..", max));
		out = value;
		return Status::ok();
	}

	Status readReal(const char *section, const char *name, double min, double max,
			double &out) const
	{
		const std::string key = std::string(section) + "." + name;
		cv::FileNode node = fs_[section][name];
		if (node.empty() || node.isNone())
			return error(key, "is missing");
		if (!node.isReal() && !node.isInt())
			return error(key, "must be a number");
		const double value = static_cast<double>(node);
		if (!std::isfinite(value) || value < min || value > max)
			return error(key, detail::concat("is ", value, ", outside ", min, "..", max));
		out = value;
		return Status::ok();
	}

	Status readDistortion(const char *section, std::array<double, 5> &out) const
	{
		const std::string key = std::string(section) + ".distortion";
		cv::FileNode node = fs_[section]["distortion"];
		if (node.empty() || node.isNone())
			return error(key, "is missing");
		if (!node.isSeq() || node.size() != 5)
			return error(key, "must be a list of 5 numbers [k1, k2, p1, p2, k3]");
		for (std::size_t i = 0; i < 5; ++i) {
			cv::FileNode item = node[static_cast<int>(i)];
			if (!item.isReal() && !item.isInt())
				return error(key, detail::concat("element ", i, " is not a number"));
			out[i] = static_cast<double>(item);
			if (!std::isfinite(out[i]))
				return error(key, detail::concat("element ", i, " is not finite"));
		}
		return Status::ok();
	}

	Status readTransform(const char *name, Transform4 &out) const
	{
		cv::FileNode node = fs_[name];
		if (node.empty() || node.isNone())
			return error(name, "is missing");
		cv::Mat matrix;
		try {
			node >> matrix;
		} catch (const cv::Exception &e) {
			return error(name, std::string("is not an opencv-matrix: ") + e.err);
		}
		if (matrix.rows != 4 || matrix.cols != 4 || matrix.channels() != 1)
			return error(name, detail::concat("must be a 4x4 opencv-matrix, not ",
							  matrix.rows, "x", matrix.cols));
		matrix.convertTo(matrix, CV_64F);
		for (int r = 0; r < 4; ++r)
			for (int c = 0; c < 4; ++c) {
				out[static_cast<std::size_t>(r * 4 + c)] = matrix.at<double>(r, c);
				if (!std::isfinite(matrix.at<double>(r, c)))
					return error(name, "has a non-finite element");
			}
		constexpr double kTolerance = 1e-6;
		if (std::abs(out[12]) > kTolerance || std::abs(out[13]) > kTolerance ||
		    std::abs(out[14]) > kTolerance || std::abs(out[15] - 1.0) > kTolerance)
			return error(name, "must have last row 0 0 0 1");
		for (int i = 0; i < 3; ++i)
			for (int j = 0; j < 3; ++j) {
				double dot = 0.0;
				for (int k = 0; k < 3; ++k)
					dot += out[static_cast<std::size_t>(i * 4 + k)] *
					       out[static_cast<std::size_t>(j * 4 + k)];
				if (std::abs(dot - (i == j ? 1.0 : 0.0)) > 1e-5)
					return error(name, "has a rotation block that is not orthonormal");
			}
		return Status::ok();
	}

private:
	const cv::FileStorage &fs_;
	std::string file_;
};

Status readCamera(const CalibrationKeys &keys, const char *section, CameraIntrinsics &camera)
{
	WAYWORD_RETURN_IF_ERROR(keys.readInt(section, "width", 1, 16384, camera.width));
	WAYWORD_RETURN_IF_ERROR(keys.readInt(section, "height", 1, 16384, camera.height));
	WAYWORD_RETURN_IF_ERROR(keys.readReal(section, "fx", 1e-3, 1e6, camera.fx));
	WAYWORD_RETURN_IF_ERROR(keys.readReal(section, "fy", 1e-3, 1e6, camera.fy));
	WAYWORD_RETURN_IF_ERROR(keys.readReal(section, "cx", -1e6, 1e6, camera.cx));
	WAYWORD_RETURN_IF_ERROR(keys.readReal(section, "cy", -1e6, 1e6, camera.cy));
	return Status::ok();
}

} /* namespace */

Expected<Calibration> readCalibration(const std::string &path)
{
	const std::string name = std::filesystem::path(path).filename().string();
	std::error_code ec;
	if (!std::filesystem::is_regular_file(path, ec))
		return makeError(StatusCode::kNotFound, path, ": file is missing");

	cv::FileStorage fs;
	try {
		if (!fs.open(path, cv::FileStorage::READ | cv::FileStorage::FORMAT_YAML))
			return makeError(StatusCode::kIoError, path, ": cannot open as OpenCV YAML");
	} catch (const cv::Exception &e) {
		return makeError(StatusCode::kParseError, path, ": not valid OpenCV YAML: ", e.err);
	}

	try {
		CalibrationKeys keys(fs, path);
		Calibration calibration;
		WAYWORD_RETURN_IF_ERROR(readCamera(keys, "rgb", calibration.rgb));
		WAYWORD_RETURN_IF_ERROR(keys.readDistortion("rgb", calibration.rgb.distortion));
		WAYWORD_RETURN_IF_ERROR(readCamera(keys, "depth", calibration.depth));
		WAYWORD_RETURN_IF_ERROR(keys.readReal("depth", "scale", 1e-6, 1e9, calibration.depth_scale));
		WAYWORD_RETURN_IF_ERROR(keys.readTransform("T_rgb_depth", calibration.T_rgb_depth));
		WAYWORD_RETURN_IF_ERROR(keys.readTransform("T_camera_imu", calibration.T_camera_imu));
		return calibration;
	} catch (const cv::Exception &e) {
		return makeError(StatusCode::kParseError, path, ": ", e.err);
	}
}

Status writeCalibration(const std::string &path, const Calibration &calibration)
{
	try {
		cv::FileStorage fs(path, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
		if (!fs.isOpened())
			return makeError(StatusCode::kIoError, path, ": cannot open for writing");
		auto writeCamera = [&fs](const char *section, const CameraIntrinsics &camera) {
			fs << section << "{";
			fs << "width" << camera.width << "height" << camera.height;
			fs << "fx" << camera.fx << "fy" << camera.fy;
			fs << "cx" << camera.cx << "cy" << camera.cy;
		};
		writeCamera("rgb", calibration.rgb);
		fs << "distortion" << "[:";
		for (double k : calibration.rgb.distortion)
			fs << k;
		fs << "]";
		fs << "}";
		writeCamera("depth", calibration.depth);
		fs << "scale" << calibration.depth_scale;
		fs << "}";
		fs << "T_rgb_depth" << cv::Mat(4, 4, CV_64F, const_cast<double *>(calibration.T_rgb_depth.data()));
		fs << "T_camera_imu" << cv::Mat(4, 4, CV_64F, const_cast<double *>(calibration.T_camera_imu.data()));
		fs.release();
	} catch (const cv::Exception &e) {
		return makeError(StatusCode::kIoError, path, ": writing calibration failed: ", e.err);
	}
	return Status::ok();
}

} /* namespace wayword::hal */
