// An articulated character in ODE built from a table of body specs (one row per
// rigid segment; models/skeleton_table.h gives the 21-body one). Every joint
// with n DOF (1..3) is a chain of n ODE hinges, proximal axis first, with
// n-1 small "link" bodies between them, so every DOF is a hinge whose angle
// can be read (dJointGetHingeAngle) and driven, and the muscle layer can bind
// to any of them. Welds are ODE fixed joints. The root is a free body (6 DOF:
// translation of its joint centre, then yaw z, pitch y, roll x: R = Rz Ry Rx).
// Anchors and axes are set in the reference pose, so zero angles are the
// reference pose. World z is up, x forward, y left. Each link body takes
// link_fraction of its segment's mass (at the joint centre), so the total mass
// is the table's, and a 2 cm sphere's inertia; under dWorldQuickStep
// (msyn_skeleton_set_stepper) a link takes quickstep_link_fraction of its
// segment's mass and quickstep_link_inertia_fraction of its inertia instead:
// links of nearly no inertia make QuickStep's Gauss-Seidel sweeps diverge
// (README, "The skeleton"). node_body (n_nodes: segments, then links)
// is the body list for msyn_snapshot_create.
//
// Each DOF is dynamic or kinematic (plugin/kinematic_drive.h). Bodies whose
// every DOF up to the root is kinematic become ODE kinematic bodies whose pose
// is set from the targets each step (they cost almost nothing in dWorldStep);
// a kinematic DOF inside a dynamic chain is a velocity-servoed hinge motor.
#ifndef MSYN_SKELETON_H
#define MSYN_SKELETON_H

#include <ode/ode.h>
#include <stddef.h>

#include "export.h"
#include "errors.h"

MSYN_BEGIN_DECLS

enum { MSYN_SK_MAX_HINGES = 3, MSYN_SK_ROOT_DOF = 6, MSYN_SK_NAME = 48 };

/// How a body hangs on its parent.
typedef enum msyn_joint_kind {
    MSYN_JOINT_FREE = 0,   ///< the root: 6 DOF
    MSYN_JOINT_FIXED = 1,  ///< a weld, 0 DOF
    MSYN_JOINT_HINGES = 2  ///< 1..3 hinges, proximal first
} msyn_joint_kind;

/// Collision/drawing shape of a segment.
typedef enum msyn_geom_kind { MSYN_GEOM_CAPSULE = 0, MSYN_GEOM_BOX = 1 } msyn_geom_kind;

/// One rigid segment, everything in metres, kg and radians in the reference pose.
typedef struct msyn_body_spec {
    char name[MSYN_SK_NAME];
    int parent;                        ///< row of the parent, -1 for the root (row 0)
    msyn_joint_kind joint;
    char joint_name[MSYN_SK_NAME];
    int n_hinges;                      ///< 1..3 for MSYN_JOINT_HINGES, else 0
    double axis[MSYN_SK_MAX_HINGES][3];///< unit hinge axes (reference pose, world), positive = named direction
    char dof_name[MSYN_SK_MAX_HINGES][MSYN_SK_NAME];
    double lo[MSYN_SK_MAX_HINGES], hi[MSYN_SK_MAX_HINGES]; ///< range of motion (rad), lo < 0 < hi
    double joint_pos[3];               ///< joint centre in the reference pose (world)
    double seg[3];                     ///< joint centre -> distal end of the segment
    double com[3];                     ///< centre of mass in the reference pose (world)
    double mass;                       ///< kg, > 0
    double inertia[3];                 ///< principal moments about the COM along x, y, z (kg m^2)
    msyn_geom_kind geom;
    double radius;                     ///< capsule radius (m)
    double box[3];                     ///< box side lengths (m), box geoms only
} msyn_body_spec;

/// Which ODE stepper advances the skeleton's world (msyn_skeleton_world_step).
typedef enum msyn_stepper {
    MSYN_STEPPER_STEP = 0,     ///< dWorldStep: exact LCP (Dantzig), the default
    MSYN_STEPPER_QUICKSTEP = 1 ///< dWorldQuickStep: projected Gauss-Seidel, quickstep_iterations sweeps
} msyn_stepper;

/// What a skeleton is built from.
typedef struct msyn_skeleton_def {
    const msyn_body_spec *bodies;
    int n_bodies;
    dWorldID world;         ///< host world (borrowed) or 0: the skeleton makes and owns one
    dSpaceID space;         ///< if non-zero, one geom per segment is created in it
    double link_fraction;   ///< each link body takes this share of its child's mass (0.01)
    double quickstep_link_fraction;         ///< under QuickStep: a link's share of the mass (0.03)
    double quickstep_link_inertia_fraction; ///< ... and of the principal inertia (0.25)
    double servo_fmax;      ///< torque cap of kinematic servos (N m); dInfinity (default) = exact velocity constraint
    double gravity;         ///< -z, used only for an owned world (9.81)
    int lazy_kinematic;     ///< 1: drive poses only the kinematic bodies jointed to dynamic
                            ///< ones (the rest on msyn_skeleton_sync); 0 (default): all, each step
    /// Where the skeleton's own frame (the table's: x forward, y left, z up) sits
    /// in the world: world = frame_rotation (row-major) * p + frame_origin.
    /// The default is the identity; an all-zero rotation is taken as identity.
    double frame_rotation[9], frame_origin[3];
    /// 1: a dynamic hinge about to cross a stop within the coming step is
    /// stopped at it by a one-step velocity motor (msyn_skeleton_drive), so it
    /// never passes it; 0 (default): ODE's stops alone, which engage only once
    /// crossed (an elbow extending at 25 rad/s passes its stop by up to 2.9 deg
    /// in a 2 ms step).
    int predictive_stops;
    msyn_stepper stepper;   ///< MSYN_STEPPER_STEP (default) or MSYN_STEPPER_QUICKSTEP
    int quickstep_iterations; ///< Gauss-Seidel sweeps per QuickStep (20, ODE's default), >= 1
} msyn_skeleton_def;

/// A built skeleton. Fields are read-only for users.
typedef struct msyn_skeleton {
    int n_bodies;           ///< segments (rows of the table)
    int n_joints;           ///< joints with DOF, the free root included
    int n_dof;              ///< 6 (root) + hinges
    int n_nodes;            ///< ODE bodies: segments + link bodies
    msyn_body_spec *spec;   ///< copy of the table
    dWorldID world;
    int own_world;
    dThreadingImplementationID threading; ///< the owned world's own (see ode_world.h), else 0
    dBodyID *body;          ///< n_bodies segment bodies
    dBodyID *node_body;     ///< n_nodes ODE bodies (segments first, then links): for snapshots
    dJointID *dof_joint;    ///< n_dof: the hinge of each DOF (0 for the root's six)
    dJointID *weld;         ///< n_bodies: the fixed joint of a welded body, else 0
    dGeomID *geom;          ///< n_bodies, or NULL without a space
    char (*dof_name)[MSYN_SK_NAME]; ///< "root_tx"... then "<joint>_<dof>"
    int *dof_body;          ///< segment owning each DOF
    // Kinematic drive (see kinematic_drive.h).
    int *kinematic;         ///< n_dof flags
    double *q_target, *qd_target; ///< n_dof targets (rad or m, rad/s or m/s)
    double servo_gain;      ///< 1/s; 0 = deadbeat 1/dt
    double servo_fmax;
    int lazy_kinematic;     ///< as in the def
    int predictive_stops;   ///< as in the def
    msyn_stepper stepper;   ///< as in the def (msyn_skeleton_set_stepper changes it)
    int quickstep_iterations;
    double link_fraction, quickstep_link_fraction, quickstep_link_inertia_fraction; ///< as in the def
    int *node_boundary;     ///< 1: kinematic node jointed to a dynamic one (always posed);
                            ///< 2: a kinematic ancestor of one; 0: neither
    // Node tree (internal): parent node, incoming DOF (-1 weld/root), reference origin and anchor.
    int *node_parent, *node_dof, *node_segment, *node_kin, *node_order;
    double *node_ref, *node_anchor, *node_axis;
    double frame_rotation[9], frame_origin[3]; ///< as in the def (identity if it was zero)
    int has_frame;          ///< 0: the frame is the identity (nothing is transformed)
} msyn_skeleton;

/// Defaults: no bodies, own world, link_fraction 0.01, servo_fmax dInfinity, gravity
/// 9.81, dWorldStep (if QuickStep: 20 iterations, links of 3% mass and 25% inertia),
/// the identity frame.
msyn_skeleton_def msyn_default_skeleton_def(void);
/// Validate the table and build the skeleton in the reference pose (all DOF
/// dynamic, targets zero); NULL with a message in err.
msyn_skeleton *msyn_skeleton_create(const msyn_skeleton_def *def, char *err, size_t err_len);
/// Destroy bodies, joints, geoms (and the world if owned).
void msyn_skeleton_destroy(msyn_skeleton *sk);
/// Row of the segment with this name, or -1.
int msyn_skeleton_find_body(const msyn_skeleton *sk, const char *name);
/// Index of the DOF with this name, or -1.
int msyn_skeleton_find_dof(const msyn_skeleton *sk, const char *name);
/// The hinge of a DOF by name (for the muscle layer), or 0.
dJointID msyn_skeleton_hinge(const msyn_skeleton *sk, const char *dof_name);
/// Current value of DOF d (hinge angle in rad; root: m or rad in the skeleton's frame,
/// root angles unwrapped near the target).
double msyn_skeleton_dof(const msyn_skeleton *sk, int d);
/// World position of the joint centre of segment b (root: its reference point).
/// Positions and velocities read from ODE are the world's; DOF values, targets
/// and poses are the skeleton's frame's (msyn_skeleton_to_frame converts).
void msyn_skeleton_joint_centre(const msyn_skeleton *sk, int b, double out[3]);
/// World position of the distal end of segment b.
void msyn_skeleton_distal_end(const msyn_skeleton *sk, int b, double out[3]);
/// A world point (or, with is_vector, a direction) in the skeleton's frame.
void msyn_skeleton_to_frame(const msyn_skeleton *sk, const double world[3], int is_vector,
                            double out[3]);
/// A point (or direction) of the skeleton's frame in the world.
void msyn_skeleton_from_frame(const msyn_skeleton *sk, const double frame[3], int is_vector,
                              double out[3]);
/// How far (rad) the worst hinge is past its range of motion now: the table's
/// lo..hi, widened for a kinematic DOF to its target (the recording itself may
/// leave the range); hinges ODE has disabled (between two posed kinematic
/// bodies) do not count.
double msyn_skeleton_stop_violation(const msyn_skeleton *sk);
/// Total mass of every ODE body (segments and links), kg.
double msyn_skeleton_total_mass(const msyn_skeleton *sk);
/// Choose the stepper and QuickStep's sweeps (>= 1; with MSYN_STEPPER_STEP, <= 0
/// keeps the current count), and set the link and segment inertias for it (see
/// above; poses and velocities are kept); 0 or MSYN_EINVAL.
int msyn_skeleton_set_stepper(msyn_skeleton *sk, msyn_stepper stepper, int quickstep_iterations);
/// Advance the skeleton's world by dt with its stepper (dWorldStep or dWorldQuickStep);
/// the one call every skeleton simulation steps through.
void msyn_skeleton_world_step(msyn_skeleton *sk, double dt);
/// Place every body at DOF values q (n_dof) and rates qd (NULL for zero).
void msyn_skeleton_set_pose(msyn_skeleton *sk, const double *q, const double *qd);
/// As set_pose, but only the bodies that are kinematic (their whole chain to the root);
/// boundary_only: only those jointed to a dynamic body.
void msyn_skeleton_place_kinematic(msyn_skeleton *sk, const double *q, const double *qd,
                                   int boundary_only);

MSYN_END_DECLS

#endif
