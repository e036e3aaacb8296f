#include "wayword/smoother/factors.h"

#include <cmath>

#include <Eigen/Cholesky>

#include "wayword/smoother/pose_graph_2d.h"

namespace wayword::smoother {

const char *factorKindName(FactorKind kind)
{
	switch (kind) {
	case FactorKind::kPrior: return "prior";
	case FactorKind::kBetweenPose2: return "between Pose2";
	case FactorKind::kBetweenPose3: return "between Pose3";
	case FactorKind::kPointInPose2: return "Point2 in Pose2";
	case FactorKind::kPointInPose3: return "Point3 in Pose3";
	case FactorKind::kRangeBearing2: return "range-bearing 2D";
	case FactorKind::kRangeBearing3: return "range-bearing 3D";
	case FactorKind::kCameraPoint3: return "camera point";
	case FactorKind::kWallLine2: return "wall line";
	case FactorKind::kDriftingBetweenPose3: return "drifting between Pose3";
	case FactorKind::kBetweenPoint3: return "between Point3";
	}
	return "?";
}

int factorArity(FactorKind kind)
{
	switch (kind) {
	case FactorKind::kPrior: return 1;
	case FactorKind::kCameraPoint3:
	case FactorKind::kDriftingBetweenPose3: return 3;
	default: return 2;
	}
}

int residualDim(const Factor &factor)
{
	switch (factor.kind) {
	case FactorKind::kPrior: return tangentDim(factor.prior_type);
	case FactorKind::kBetweenPose2: return 3;
	case FactorKind::kBetweenPose3: return 6;
	case FactorKind::kPointInPose2: return 2;
	case FactorKind::kPointInPose3: return 3;
	case FactorKind::kRangeBearing2: return 2;
	case FactorKind::kRangeBearing3: return 3;
	case FactorKind::kCameraPoint3: return 3;
	case FactorKind::kWallLine2: return 2;
	case FactorKind::kDriftingBetweenPose3: return 6;
	case FactorKind::kBetweenPoint3: return 3;
	}
	return 0;
}

VariableType requiredType(const Factor &factor, int slot)
{
	switch (factor.kind) {
	case FactorKind::kPrior: return factor.prior_type;
	case FactorKind::kBetweenPose2: return VariableType::kPose2;
	case FactorKind::kBetweenPose3: return VariableType::kPose3;
	case FactorKind::kPointInPose2:
	case FactorKind::kRangeBearing2: return slot == 0 ? VariableType::kPose2 : VariableType::kPoint2;
	case FactorKind::kPointInPose3:
	case FactorKind::kRangeBearing3: return slot == 0 ? VariableType::kPose3 : VariableType::kPoint3;
	case FactorKind::kCameraPoint3: return slot == 2 ? VariableType::kPoint3 : VariableType::kPose3;
	case FactorKind::kWallLine2: return slot == 0 ? VariableType::kPose2 : VariableType::kLine2;
	case FactorKind::kDriftingBetweenPose3: return slot == 2 ? VariableType::kPoint3 : VariableType::kPose3;
	case FactorKind::kBetweenPoint3: return VariableType::kPoint3;
	}
	return VariableType::kPose2;
}

namespace {

Expected<Eigen::Matrix<double, 6, 6>> upperCholesky(const Eigen::MatrixXd &M, const char *what)
{
	const auto n = M.rows();
	if (n < 1 || n > 6 || M.cols() != n)
		return makeError(StatusCode::kInvalidArgument, what, " must be square, 1x1 to 6x6; got ", M.rows(), "x", M.cols());
	if (!M.allFinite())
		return makeError(StatusCode::kInvalidArgument, what, " has a non-finite entry");
	if ((M - M.transpose()).cwiseAbs().maxCoeff() > 1e-9 * std::max(1.0, M.cwiseAbs().maxCoeff()))
		return makeError(StatusCode::kInvalidArgument, what, " is not symmetric");
	const Eigen::LLT<Eigen::MatrixXd> llt(M);
	if (llt.info() != Eigen::Success)
		return makeError(StatusCode::kInvalidArgument, what, " is not positive definite");
	Eigen::Matrix<double, 6, 6> R = Eigen::Matrix<double, 6, 6>::Zero();
	R.topLeftCorner(n, n) = llt.matrixU();
	return R;
}

/* 2 vec(q) with q.w >= 0, and q with that sign. */
Eigen::Vector3d rotationError(Eigen::Quaterniond &q)
{
	if (q.w() < 0.0)
		q.coeffs() = -q.coeffs();
	return 2.0 * q.vec();
}

/* d(2 vec(q (x) Exp(delta)))/d delta and d(2 vec(Exp(delta) (x) q))/d delta. */
Eigen::Matrix3d rightRotationJacobian(const Eigen::Quaterniond &q)
{
	return q.w() * Eigen::Matrix3d::Identity() + skew(q.vec());
}
Eigen::Matrix3d leftRotationJacobian(const Eigen::Quaterniond &q)
{
	return q.w() * Eigen::Matrix3d::Identity() - skew(q.vec());
}

/* Point in a Pose3's frame, with its Jacobians (pose tangent 3x6, point 3x3). */
Eigen::Vector3d pointInPose3(const Value &pose, const Value &point, Eigen::Matrix<double, 3, 6> *d_pose,
			     Eigen::Matrix3d *d_point)
{
	const Eigen::Matrix3d Rt = rotationOf(pose).toRotationMatrix().transpose();
	const Eigen::Vector3d p = Rt * (point.head<3>() - translationOf(pose));
	if (d_pose) {
		d_pose->leftCols<3>() = -Eigen::Matrix3d::Identity();
		d_pose->rightCols<3>() = skew(p);
	}
	if (d_point)
		*d_point = Rt;
	return p;
}

} /* namespace */

Expected<Eigen::Matrix<double, 6, 6>> sqrtInformationFromCovariance(const Eigen::MatrixXd &covariance)
{
	const auto n = covariance.rows();
	if (n < 1 || n > 6 || covariance.cols() != n || !covariance.allFinite())
		return makeError(StatusCode::kInvalidArgument, "covariance must be a finite square matrix of 1x1 to 6x6");
	const Eigen::LLT<Eigen::MatrixXd> llt(covariance);
	if (llt.info() != Eigen::Success)
		return makeError(StatusCode::kInvalidArgument, "covariance is not positive definite");
	return upperCholesky(covariance.inverse(), "information (the inverse covariance)");
}

Expected<Eigen::Matrix<double, 6, 6>> sqrtInformationFromInformation(const Eigen::MatrixXd &information)
{
	return upperCholesky(information, "information");
}

Eigen::Matrix<double, 6, 6> sqrtInformationFromSigmas(std::initializer_list<double> sigmas)
{
	Eigen::Matrix<double, 6, 6> R = Eigen::Matrix<double, 6, 6>::Zero();
	int i = 0;
	for (const double sigma : sigmas) {
		if (i == 6)
			break;
		R(i, i) = 1.0 / sigma;
		++i;
	}
	return R;
}

Factor priorFactor(int variable, VariableType type, const Value &z, const Eigen::Matrix<double, 6, 6> &sqrt_information)
{
	Factor f;
	f.kind = FactorKind::kPrior;
	f.variables = {variable, -1, -1};
	f.prior_type = type;
	f.z = z;
	f.sqrt_information = sqrt_information;
	return f;
}

Factor betweenFactor(FactorKind kind, int a, int b, const Value &z, const Eigen::Matrix<double, 6, 6> &sqrt_information)
{
	Factor f;
	f.kind = kind;
	f.variables = {a, b, -1};
	f.z = z;
	f.sqrt_information = sqrt_information;
	return f;
}

Factor pointFactor(FactorKind kind, int pose, int point, const Value &z, const Eigen::Matrix<double, 6, 6> &sqrt_information)
{
	return betweenFactor(kind, pose, point, z, sqrt_information);
}

Factor cameraPointFactor(int body, int extrinsic, int point, const Eigen::Vector3d &in_camera,
			 const Eigen::Matrix<double, 6, 6> &sqrt_information)
{
	Factor f;
	f.kind = FactorKind::kCameraPoint3;
	f.variables = {body, extrinsic, point};
	f.z = point3Value(in_camera);
	f.sqrt_information = sqrt_information;
	return f;
}

Factor wallLineFactor(int pose, int line, double phi, double rho, const Eigen::Matrix<double, 6, 6> &sqrt_information)
{
	Factor f;
	f.kind = FactorKind::kWallLine2;
	f.variables = {pose, line, -1};
	f.z = line2Value(phi, rho);
	f.sqrt_information = sqrt_information;
	return f;
}

Factor driftingBetweenFactor(int a, int b, int drift_rate, const Value &z, double distance,
			     const Eigen::Matrix<double, 6, 6> &sqrt_information)
{
	Factor f = betweenFactor(FactorKind::kDriftingBetweenPose3, a, b, z, sqrt_information);
	f.variables[2] = drift_rate;
	f.drift_distance = distance;
	return f;
}

Status validateFactor(const Factor &factor)
{
	const int arity = factorArity(factor.kind);
	for (int k = 0; k < arity; ++k)
		if (factor.variables[static_cast<std::size_t>(k)] < 0)
			return makeError(StatusCode::kInvalidArgument, factorKindName(factor.kind), " factor: variable ", k,
					 " is not set");
	if (!factor.z.allFinite())
		return makeError(StatusCode::kInvalidArgument, factorKindName(factor.kind), " factor: non-finite measurement");
	if (factor.kind == FactorKind::kDriftingBetweenPose3 && !(factor.drift_distance >= 0.0 && std::isfinite(factor.drift_distance)))
		return makeError(StatusCode::kInvalidArgument, factorKindName(factor.kind), " factor: the distance walked (", factor.drift_distance,
				 " m) must be finite and not negative");
	if (factor.kind == FactorKind::kBetweenPoint3 && !(factor.decay > 0.0 && factor.decay <= 1.0))
		return makeError(StatusCode::kInvalidArgument, factorKindName(factor.kind), " factor: decay ", factor.decay, " is outside (0, 1]");
	const bool poseValued = factor.kind == FactorKind::kBetweenPose3 || factor.kind == FactorKind::kDriftingBetweenPose3 ||
				(factor.kind == FactorKind::kPrior && factor.prior_type == VariableType::kPose3);
	if (poseValued && std::abs(factor.z.tail<4>().norm() - 1.0) > 1e-6)
		return makeError(StatusCode::kInvalidArgument, factorKindName(factor.kind),
				 " factor: the measured rotation is not a unit quaternion");
	const int d = residualDim(factor);
	const auto R = factor.sqrt_information.topLeftCorner(d, d);
	if (!R.allFinite())
		return makeError(StatusCode::kInvalidArgument, factorKindName(factor.kind), " factor: non-finite noise");
	for (int r = 0; r < d; ++r) {
		if (!(R(r, r) > 0.0))
			return makeError(StatusCode::kInvalidArgument, factorKindName(factor.kind),
					 " factor: noise is not positive definite (square-root information diagonal ", r,
					 " is ", R(r, r), ")");
		for (int c = 0; c < r; ++c)
			if (R(r, c) != 0.0)
				return makeError(StatusCode::kInvalidArgument, factorKindName(factor.kind),
						 " factor: square-root information must be upper triangular");
	}
	if (factor.kernel != RobustKernel::kNone && !(factor.kernel_width > 0.0 && std::isfinite(factor.kernel_width)))
		return makeError(StatusCode::kInvalidArgument, factorKindName(factor.kind),
				 " factor: robust kernel width must be positive");
	return Status::ok();
}

Eigen::Vector3d rangeBearing3(const Eigen::Vector3d &p)
{
	const double horizontal = std::hypot(p.x(), p.y());
	return {p.norm(), std::atan2(p.y(), p.x()), std::atan2(p.z(), horizontal)};
}

void evaluateFactor(const Factor &factor, const std::array<const Value *, 3> &values, ResidualVector &r,
		    std::array<JacobianBlock, 3> *J)
{
	r.setZero();
	if (J)
		for (JacobianBlock &block : *J)
			block.setZero();
	const Value &a = *values[0];
	switch (factor.kind) {
	case FactorKind::kPrior: {
		const VariableType type = factor.prior_type;
		if (type == VariableType::kPose3) {
			const Eigen::Quaterniond qz = rotationOf(factor.z);
			Eigen::Quaterniond e = qz.conjugate() * rotationOf(a);
			r.head<3>() = qz.conjugate() * (translationOf(a) - translationOf(factor.z));
			r.segment<3>(3) = rotationError(e);
			if (J) {
				(*J)[0].topLeftCorner<3, 3>() = (qz.conjugate() * rotationOf(a)).toRotationMatrix();
				(*J)[0].block<3, 3>(3, 3) = rightRotationJacobian(e);
			}
		} else {
			const int d = tangentDim(type);
			r.head(d) = a.head(d) - factor.z.head(d);
			if (type == VariableType::kPose2)
				r[2] = wrapAngle(r[2]);
			if (type == VariableType::kLine2)
				r[0] = wrapAngle(r[0]);
			if (J)
				(*J)[0].topLeftCorner(d, d).setIdentity();
		}
		return;
	}
	case FactorKind::kBetweenPose2: {
		Eigen::Matrix3d Ji, Jj;
		r.head<3>() = betweenResidual(a.head<3>(), values[1]->head<3>(), factor.z.head<3>(), J ? &Ji : nullptr,
					      J ? &Jj : nullptr);
		if (J) {
			(*J)[0].topLeftCorner<3, 3>() = Ji;
			(*J)[1].topLeftCorner<3, 3>() = Jj;
		}
		return;
	}
	case FactorKind::kBetweenPose3:
	case FactorKind::kDriftingBetweenPose3: {
		const Value &b = *values[1];
		const bool drifting = factor.kind == FactorKind::kDriftingBetweenPose3;
		const Eigen::Quaterniond qi = rotationOf(a), qj = rotationOf(b), qz = rotationOf(factor.z);
		const Eigen::Matrix3d Rzt = qz.conjugate().toRotationMatrix();
		/* The odometry saw b where it lies plus the drift it gathered on the way. */
		const Eigen::Vector3d drift = drifting ? Eigen::Vector3d(factor.drift_distance * values[2]->head<3>()) : Eigen::Vector3d::Zero();
		const Eigen::Vector3d D = qi.conjugate() * (translationOf(b) + drift - translationOf(a));
		Eigen::Quaterniond e = qz.conjugate() * qi.conjugate() * qj;
		r.head<3>() = Rzt * (D - translationOf(factor.z));
		r.segment<3>(3) = rotationError(e);
		if (J) {
			(*J)[0].topLeftCorner<3, 3>() = -Rzt;
			(*J)[0].block<3, 3>(0, 3) = Rzt * skew(D);
			(*J)[0].block<3, 3>(3, 3) = -leftRotationJacobian(e) * Rzt;
			(*J)[1].topLeftCorner<3, 3>() = Rzt * (qi.conjugate() * qj).toRotationMatrix();
			(*J)[1].block<3, 3>(3, 3) = rightRotationJacobian(e);
			if (drifting)
				(*J)[2].topLeftCorner<3, 3>() = factor.drift_distance * Rzt * qi.conjugate().toRotationMatrix();
		}
		return;
	}
	case FactorKind::kBetweenPoint3: {
		r.head<3>() = values[1]->head<3>() - factor.decay * a.head<3>() - factor.z.head<3>();
		if (J) {
			(*J)[0].topLeftCorner<3, 3>() = -factor.decay * Eigen::Matrix3d::Identity();
			(*J)[1].topLeftCorner<3, 3>().setIdentity();
		}
		return;
	}
	case FactorKind::kPointInPose2:
	case FactorKind::kRangeBearing2: {
		Eigen::Matrix<double, 2, 3> Jp;
		Eigen::Matrix2d Jl;
		const Eigen::Vector2d p = pointResidual(a.head<3>(), values[1]->head<2>(), Eigen::Vector2d::Zero(), &Jp, &Jl);
		if (factor.kind == FactorKind::kPointInPose2) {
			r.head<2>() = p - factor.z.head<2>();
			if (J) {
				(*J)[0].topLeftCorner<2, 3>() = Jp;
				(*J)[1].topLeftCorner<2, 2>() = Jl;
			}
			return;
		}
		const double range = p.norm();
		r[0] = range - factor.z[0];
		r[1] = wrapAngle(std::atan2(p.y(), p.x()) - factor.z[1]);
		if (J) {
			const double safe = std::max(range, 1e-9);
			Eigen::Matrix2d D;
			D.row(0) = p.transpose() / safe;
			D.row(1) << -p.y() / (safe * safe), p.x() / (safe * safe);
			(*J)[0].topLeftCorner<2, 3>() = D * Jp;
			(*J)[1].topLeftCorner<2, 2>() = D * Jl;
		}
		return;
	}
	case FactorKind::kPointInPose3:
	case FactorKind::kRangeBearing3: {
		Eigen::Matrix<double, 3, 6> Jp;
		Eigen::Matrix3d Jl;
		const Eigen::Vector3d p = pointInPose3(a, *values[1], &Jp, &Jl);
		if (factor.kind == FactorKind::kPointInPose3) {
			r.head<3>() = p - factor.z.head<3>();
			if (J) {
				(*J)[0].topLeftCorner<3, 6>() = Jp;
				(*J)[1].topLeftCorner<3, 3>() = Jl;
			}
			return;
		}
		const Eigen::Vector3d m = rangeBearing3(p);
		r[0] = m[0] - factor.z[0];
		r[1] = wrapAngle(m[1] - factor.z[1]);
		r[2] = wrapAngle(m[2] - factor.z[2]);
		if (J) {
			const double range = std::max(m[0], 1e-9);
			const double h2 = std::max(p.x() * p.x() + p.y() * p.y(), 1e-18);
			const double h = std::sqrt(h2);
			Eigen::Matrix3d D;
			D.row(0) = p.transpose() / range;
			D.row(1) << -p.y() / h2, p.x() / h2, 0.0;
			D.row(2) << -p.x() * p.z() / (range * range * h), -p.y() * p.z() / (range * range * h), h / (range * range);
			(*J)[0].topLeftCorner<3, 6>() = D * Jp;
			(*J)[1].topLeftCorner<3, 3>() = D * Jl;
		}
		return;
	}
	case FactorKind::kCameraPoint3: {
		const Value &extrinsic = *values[1];
		Eigen::Matrix<double, 3, 6> Jbody;
		Eigen::Matrix3d Jl;
		const Eigen::Vector3d q = pointInPose3(a, *values[2], &Jbody, &Jl);
		const Eigen::Matrix3d Ret = rotationOf(extrinsic).toRotationMatrix().transpose();
		const Eigen::Vector3d pc = Ret * (q - translationOf(extrinsic));
		r.head<3>() = pc - factor.z.head<3>();
		if (J) {
			(*J)[0].topLeftCorner<3, 6>() = Ret * Jbody;
			(*J)[1].topLeftCorner<3, 3>() = -Eigen::Matrix3d::Identity();
			(*J)[1].block<3, 3>(0, 3) = skew(pc);
			(*J)[2].topLeftCorner<3, 3>() = Ret * Jl;
		}
		return;
	}
	case FactorKind::kWallLine2: {
		const Value &line = *values[1];
		const double phi = line[0], rho = line[1];
		const double c = std::cos(phi), s = std::sin(phi);
		double phiB = phi - a[2];
		double rhoB = rho - (a[0] * c + a[1] * s);
		/* The wall seen from the other side: the same line with the normal flipped. */
		const double flip = rhoB < 0.0 ? -1.0 : 1.0;
		if (flip < 0.0) {
			phiB += M_PI;
			rhoB = -rhoB;
		}
		r[0] = wrapAngle(phiB - factor.z[0]);
		r[1] = rhoB - factor.z[1];
		if (J) {
			(*J)[0].topLeftCorner<2, 3>() << 0.0, 0.0, -1.0, -flip * c, -flip * s, 0.0;
			(*J)[1].topLeftCorner<2, 2>() << 1.0, 0.0, flip * (a[0] * s - a[1] * c), flip;
		}
		return;
	}
	}
}

double robustWeight(const Factor &factor, double s)
{
	const double k = factor.kernel_width;
	switch (factor.kernel) {
	case RobustKernel::kNone: return 1.0;
	case RobustKernel::kHuber: {
		const double e = std::sqrt(s);
		return e <= k ? 1.0 : k / e;
	}
	case RobustKernel::kCauchy: return 1.0 / (1.0 + s / (k * k));
	}
	return 1.0;
}

} /* namespace wayword::smoother */
