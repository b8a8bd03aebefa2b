// brvean's forward library in one include: the plain config structs, their
// validation, the bridge and vehicle models, the simulator (Simulate), modes,
// influence lines, spectra and road profiles. Link brvean::forward.
// Errors: InputError for bad input (the message names the field), RunError
// for a run that cannot complete (brvean/errors.h).
#pragma once

#include "brvean/beam_model.h"
#include "brvean/bridge_model.h"
#include "brvean/config.h"
#include "brvean/errors.h"
#include "brvean/hysteretic_spring.h"
#include "brvean/impulse_response.h"
#include "brvean/influence.h"
#include "brvean/interaction_solver.h"
#include "brvean/interrupt.h"
#include "brvean/linear_algebra.h"
#include "brvean/natural_modes.h"
#include "brvean/newmark.h"
#include "brvean/outputs.h"
#include "brvean/rigid_truck.h"
#include "brvean/road_profile.h"
#include "brvean/sections.h"
#include "brvean/slab_girder_model.h"
#include "brvean/sparse_solver.h"
#include "brvean/spectrum.h"
#include "brvean/thread_pool.h"
#include "brvean/trajectory.h"
#include "brvean/validation.h"
#include "brvean/vehicle.h"
