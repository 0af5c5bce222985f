/// @file
/// The robot YAML the fitter writes (a complete config/<robot>.yaml, robot_config.h's schema and
/// the component sections of a template): the fitted segments with their metrics as comments,
/// the exclusions, effectors and rest posture, and the template's sections mapped to the robot.
/// Coordinates and joint values are rounded to 0.1 mm (0.1 mrad), primitives outwards, so that
/// every written primitive contains the fitted one.
#pragma once

#include <self_collision_avoidance/fitting/capsule_fit.h>
#include <self_collision_avoidance/fitting/gain_template.h>

#include <optional>
#include <string>
#include <vector>

namespace self_collision_avoidance
{
/// `v` with `digits` decimals, trailing zeros dropped (0.1200 -> 0.12, -0.0000 -> 0): the form
/// every number of the file and of the fitter's messages has.
std::string fixedDecimals(double v, int digits = 4);

/// A primitive rounded outwards to 0.1 mm: it contains `p`.
Primitive roundedOutwards(const Primitive& p);
/// `outer` with its radius grown (in steps of 0.1 mm) until it contains `inner`.
Primitive grownToContain(Primitive outer, const Primitive& inner);

/// One link's fit as the file lists it.
struct FittedSegment
{
  Segment segment;       ///< the fit rounded outwards, the coarse primitive grown to contain the fine ones
  LinkFit fit;           ///< the fit itself (its metrics go into the file)
  std::string geometry;  ///< what it was fitted to, e.g. "collision: 1 mesh; trunk link"
};
FittedSegment fitSegment(const LinkGeometry& geometry, int link_index, bool trunk_link, const LinkFitOptions& options);
/// The coarse primitive's volume over the geometry's is above `warn_ratio` (the coarse layer
/// would refine the link often); false where the geometry volume is unknown.
bool coarseTooLarge(const LinkFit& fit, double warn_ratio);

/// A pair as the file and the fitter's messages name it: "[link_a, link_b]".
std::string pairName(const CapsuleModel& c, const SegmentPair& p);
/// Why a rigid or inseparable pair is excluded, with its figure, e.g. "inseparable: at most
/// 31.2 mm apart over its 2 path DOFs (l_elbow, l_wrist_yaw)".
std::string separationText(const PairSeparation& s);
/// How choosePairs searched: the pair count, the grid bound, the random samples and their seed.
/// The comment of a neighbour pair: its joint group and the group's spread.
std::string neighbourText(const NeighbourPair& n);
std::string searchSummary(const FittedPairs& pairs);
/// A pair that keeps the rest posture from being clear: its distance there and what to change.
std::string restBlockerText(const RestBlocker& b);

/// Everything the fitting writes into a robot YAML.
struct RobotYaml
{
  std::string robot;                        ///< the URDF's name
  std::string urdf;                         ///< where the URDF was read
  std::string command_line;                 ///< how the fitter was run
  std::string template_yaml;                ///< where the template was read
  std::vector<std::string> errors;          ///< per unreadable element, "link L: ..."
  std::vector<std::string> no_geometry;     ///< links without geometry
  std::vector<std::string> ignored_visual;  ///< links with only visual geometry, not used
  std::vector<std::string> merged_fingers;  ///< "finger (into hand)": geometry in the hand's segment
  Zones zones;                              ///< the template's
  std::vector<FittedSegment> segments;
  double warn_ratio = 3.0;  ///< see coarseTooLarge
  FittedPairs pairs;
  bool effectors_given = false;  ///< false: found by findArmEffectors from `trunk`
  std::string trunk;             ///< the trunk link ("?" if none)
  std::vector<Effector> effectors;
  RestPostureResult rest;
  double rest_margin = 0.0;                 ///< RestPostureOptions::margin
  std::vector<Dof> dofs;                    ///< the robot's, in order: the rest posture's entries
  std::vector<std::string> template_notes;  ///< the template's DOFs renamed and dropped
  std::vector<GainSection> gains;
  std::optional<PlanarBase> floating_base;  ///< written as floating_base when set
  std::vector<bool> commanded;  ///< per DOF; motion_control.commanded_joints unless all are
};

/// The file's text, through yaml-cpp's emitter.
std::string robotYamlText(const RobotYaml& content);

}  // namespace self_collision_avoidance
