// The nominal kinematic model from models/pepper.urdf: the Pepper facts of docs/architecture.md,
// and Jacobians against finite differences of the forward kinematics.
#include <gtest/gtest.h>

#include <random>

#include "support/test_support.hpp"
#include "vsgrasp/robot_model/robot_model.hpp"

using namespace vsgrasp;

namespace {
std::shared_ptr<const RobotModel> pepper() {
  static auto m = RobotModel::load(test::source_path("models/pepper.urdf"));
  return m;
}
Eigen::VectorXd random_q(const KinematicChain& c, std::mt19937& rng) {
  Eigen::VectorXd q(c.dof());
  for (std::size_t i = 0; i < c.dof(); ++i) {
    double lo = c.joint(i).lower, hi = c.joint(i).upper;
    if (!std::isfinite(lo)) lo = -M_PI, hi = M_PI;
    q[static_cast<Eigen::Index>(i)] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}
// Twist of the tip (v, omega) in the base frame by central differences.
Eigen::Matrix<double, 6, Eigen::Dynamic> numeric_jacobian(const KinematicChain& c, const Eigen::VectorXd& q) {
  const double h = 1e-6;
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, q.size());
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    Eigen::VectorXd qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    const Eigen::Isometry3d Tp = c.fk(qp), Tm = c.fk(qm);
    J.block<3, 1>(0, i) = (Tp.translation() - Tm.translation()) / (2 * h);
    const Eigen::Matrix3d dR = (Tp.linear() - Tm.linear()) / (2 * h);
    const Eigen::Matrix3d W = dR * c.fk(q).linear().transpose();  // skew(omega)
    J.block<3, 1>(3, i) = Eigen::Vector3d(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1)) / 2;
  }
  return J;
}
}  // namespace

TEST(RobotModel, PepperFactsOfTheArchitecturePage) {
  auto m = pepper();
  const JointInfo& sp = m->joint("RShoulderPitch");
  EXPECT_NEAR(sp.lower, -2.08567, 1e-9);
  EXPECT_NEAR(sp.max_velocity, 7.34, 0.01);
  EXPECT_TRUE(sp.axis.isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_NEAR(m->joint("RShoulderRoll").upper, -0.00873, 1e-4);
  EXPECT_NEAR(m->joint("RElbowRoll").lower, 0.00873, 1e-4);
  EXPECT_NEAR(m->joint("RWristYaw").max_velocity, 17.38, 0.01);
  EXPECT_NEAR(m->joint("HeadPitch").lower, -0.706858, 1e-9);
  EXPECT_EQ(m->joint("RFinger23").mimic_joint, "RHand");

  // Shoulder 0.907 m and HeadYaw 0.990 m above the floor (zero base pose).
  const auto shoulder = m->chain("odom", "RShoulder");
  EXPECT_NEAR(shoulder.fk(Eigen::VectorXd::Zero(shoulder.dof())).translation().z(), 0.907, 1e-3);
  const auto neck = m->chain("odom", "Neck");
  EXPECT_NEAR(neck.fk(Eigen::VectorXd::Zero(neck.dof())).translation().z(), 0.990, 1e-3);

  // Camera optical frame: z forward and 40 deg down, x to the right.
  const auto cam = m->chain("torso", "CameraBottom_optical_frame");
  ASSERT_EQ(cam.joint_names(), (std::vector<std::string>{"HeadYaw", "HeadPitch"}));
  const Eigen::Isometry3d tMc = cam.fk(Eigen::Vector2d::Zero());
  const Eigen::Vector3d z = tMc.linear().col(2), x = tMc.linear().col(0);
  EXPECT_NEAR(std::atan2(-z.z(), z.x()), 0.698132, 1e-6);
  EXPECT_NEAR(x.y(), -1.0, 1e-9);
  EXPECT_NEAR(tMc.translation().x(), -0.038 + 0.09262, 1e-9);
}

TEST(RobotModel, ArmChainAndLimits) {
  const auto arm = pepper()->chain("torso", "r_wrist");
  ASSERT_EQ(arm.joint_names(),
            (std::vector<std::string>{"RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw"}));
  // Arm straight ahead at q = 0: wrist 0.1812 + 0.15 m in front of the shoulder (elbow pitched 9 deg).
  const Eigen::Isometry3d T = arm.fk(Eigen::VectorXd::Zero(5));
  EXPECT_NEAR(T.translation().x(), -0.057 + 0.1812 + 0.15 * std::cos(0.157079), 1e-6);
  EXPECT_NEAR(T.translation().y(), -0.14974 - 0.015, 1e-9);
  EXPECT_NEAR(T.translation().z(), 0.08682 + 0.00013 + 0.15 * std::sin(0.157079), 1e-6);
  EXPECT_THROW(arm.fk(Eigen::VectorXd::Zero(4)), RobotModelError);
}

TEST(RobotModel, JacobiansMatchFiniteDifferences) {
  auto m = pepper();
  std::mt19937 rng(7);
  for (const auto& [base, tip] : std::vector<std::pair<std::string, std::string>>{
           {"torso", "r_wrist"}, {"torso", "r_gripper"}, {"torso", "CameraBottom_optical_frame"}, {"odom", "r_wrist"}}) {
    const auto c = m->chain(base, tip);
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd q = random_q(c, rng);
      const auto J = c.jacobian_base(q);
      const auto Jn = numeric_jacobian(c, q);
      EXPECT_LT((J - Jn).cwiseAbs().maxCoeff(), 1e-7) << base << " -> " << tip << " trial " << trial;
      // eJe: the same twist expressed in the tip frame.
      const Eigen::Matrix3d R = c.fk(q).linear();
      const auto eJe = c.jacobian_tip(q);
      EXPECT_LT((R * eJe.topRows<3>() - J.topRows<3>()).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_LT((R * eJe.bottomRows<3>() - J.bottomRows<3>()).cwiseAbs().maxCoeff(), 1e-12);
    }
  }
}

TEST(RobotModel, BrokenUrdfIsAClearError) {
  try {
    RobotModel::from_string("<robot name='x'><link name='a'/><joint name='j' type='revolute'>"
                            "<parent link='a'/><child link='missing'/></joint></robot>",
                            "broken.urdf");
    FAIL() << "no error";
  } catch (const RobotModelError& e) {
    EXPECT_NE(std::string(e.what()).find("broken.urdf"), std::string::npos) << e.what();
  }
  EXPECT_THROW(RobotModel::load("/nonexistent/pepper.urdf"), RobotModelError);
  EXPECT_THROW(pepper()->chain("r_wrist", "torso"), RobotModelError);
  EXPECT_THROW(pepper()->chain("torso", "nolink"), RobotModelError);
}
