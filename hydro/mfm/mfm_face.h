/* MFM's constants of a face that depend only on the two phases, tabulated once per force
 * loop instead of computed per pair. */
#ifndef MFMSPH_MFM_FACE_H
#define MFMSPH_MFM_FACE_H

#include "common.h"
#include "runparams.h"

/* Harmonic-mean face viscosity 2 mu_a mu_b / (mu_a + mu_b) of phases a, b (0 where both are
 * inviscid) [pressure time]. */
extern double mfm_mu_face[MAX_PHASES][MAX_PHASES];

/* Fill the tables from the run's phases. */
void mfm_face_tables(const struct run_params *rp);

#endif
