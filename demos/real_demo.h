// msyn demo --real: the pipeline on the bundled real recording
// (models/data/pyomeca: a seated right-arm box lift, markers and EMG captured
// together in one C3D file): the arm's angles from the markers (target.csv,
// kinematics.csv in the output folder), the EMG chain and NMF on the same
// recording with C(t) time-aligned with the motion (--emg-aligned), the box
// held over the window its markers move in (core/motion_window.h), its mass
// calibrated with the muscles; the shoulder-elbow muscle set
// (models/data/muscles/elbow_shoulder.json) on shoulder and elbow flexion, the
// wrist following the recording; raw, calibrated and adapted replays as the
// main demo reports them.
#ifndef MSYN_REAL_DEMO_H
#define MSYN_REAL_DEMO_H

#include "pipeline_job.h"

/// Run it with job's out, report, glb and options; an exit status.
int msyn_real_demo(msyn_job *job);

#endif
