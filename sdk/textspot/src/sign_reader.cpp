#include "wayword/textspot/sign_reader.h"

#include <algorithm>
#include <cmath>

namespace wayword::textspot {

float quadHeight(const std::array<float, 8> &q)
{
	return 0.5f * (std::hypot(q[6] - q[0], q[7] - q[1]) + std::hypot(q[4] - q[2], q[5] - q[3]));
}

float quadWidth(const std::array<float, 8> &q)
{
	return 0.5f * (std::hypot(q[2] - q[0], q[3] - q[1]) + std::hypot(q[4] - q[6], q[5] - q[7]));
}

std::array<float, 8> movedQuad(const std::array<float, 8> &quad, float dx, float dy)
{
	std::array<float, 8> q = quad;
	for (std::size_t k = 0; k < 4; ++k)
		q[2 * k] += dx, q[2 * k + 1] += dy;
	return q;
}

SignReader::SignReader(std::size_t words, const SignReaderConfig &config) : config_(config), verifier_(words, 1, 1) {}

Status SignReader::setModels(const PlacementVerifier &readers)
{
	if (readers.words() != verifier_.words())
		return makeError(StatusCode::kInvalidArgument, "sign reader: models of ", readers.words(), " words for a lexicon of ", verifier_.words());
	verifier_.clear();
	for (std::size_t w = 0; w < readers.words(); ++w)
		if (readers.hasModel(static_cast<int>(w)))
			WAYWORD_RETURN_IF_ERROR(verifier_.setModel(static_cast<int>(w), readers.bias(static_cast<int>(w)), readers.weights(static_cast<int>(w))));
	return Status::ok();
}

bool SignReader::score(const cv::Mat &gray, const std::array<float, 8> &predicted, int word, float dx, float dy, float &logit)
{
	const std::array<float, 8> moved = movedQuad(predicted, dx, dy);
	const float margin = static_cast<float>(config_.frame_margin) + config_.edge_margin_heights * quadHeight(predicted);
	for (std::size_t k = 0; k < 4; ++k) {
		const float u = moved[2 * k], v = moved[2 * k + 1];
		if (u < margin || v < margin || u > static_cast<float>(gray.cols - 1) - margin || v > static_cast<float>(gray.rows - 1) - margin)
			return false;
	}
	if (!verifier_.describeQuad(gray, moved))
		return false;
	logit = verifier_.logit(word);
	return true;
}

SignReading SignReader::read(const cv::Mat &gray, const std::array<float, 8> &predicted, int word)
{
	SignReading best;
	best.logit = -1e30f;
	const float height = quadHeight(predicted);
	const float width = quadWidth(predicted);
	if (!verifier_.hasModel(word) || gray.empty() || gray.type() != CV_8UC1 || !(height >= config_.min_height_px) || !(width >= config_.min_width_px))
		return best;
	const int steps = std::max(0, config_.steps_across);
	/* Across by a share of the height, but at most half the width: a narrow grazing view would be searched off its word. */
	const float across = std::min(config_.search_across * height, 0.5f * width);
	const float stepAcross = steps > 0 ? across / static_cast<float>(steps) : 0.0f;
	const float stepUp = config_.search_up * height;
	float bestX = 0.0f, bestY = 0.0f;
	const auto tryAt = [&](float dx, float dy) {
		float logit = 0.0f;
		if (!score(gray, predicted, word, dx, dy, logit))
			return;
		++best.placements;
		if (logit > best.logit)
			best.logit = logit, bestX = dx, bestY = dy;
	};
	for (int j = -1; j <= 1; ++j)
		for (int i = -steps; i <= steps; ++i)
			tryAt(static_cast<float>(i) * stepAcross, static_cast<float>(j) * stepUp);
	if (best.placements == 0)
		return best;
	/* Half a step each way around the best of the grid. */
	const float coarseX = bestX, coarseY = bestY;
	for (int j = -1; j <= 1; ++j)
		for (int i = -1; i <= 1; ++i)
			if (i != 0 || j != 0)
				tryAt(coarseX + 0.5f * static_cast<float>(i) * stepAcross, coarseY + 0.5f * static_cast<float>(j) * stepUp);
	best.quad = movedQuad(predicted, bestX, bestY);
	best.read = best.logit >= config_.min_logit;
	return best;
}

} /* namespace wayword::textspot */
