/* MFM's diagnostics: the step counter its messages quote, and the last link of the
 * flux fallback chain (hydro_mfm.h): a face whose Riemann problem has no finite
 * solution even at first order. */
#ifndef MFMSPH_MFM_DIAG_H
#define MFMSPH_MFM_DIAG_H

#include <stddef.h>
#include "particles.h"

/* Force evaluations on this rank so far, minus one. The engine evaluates forces once
 * at the start and once per step, so this is the step number its messages use. */
extern long mfm_step;

/* Faces reported by mfm_report_failure on this rank (the first few are printed). */
extern long mfm_failures;

/* Faces whose reconstructed states were unphysical and fell back to first order. */
extern long mfm_first_order_faces;

/* Faces where a particle sat at its tension limit and the face got the tension-limit flux. */
extern long mfm_cavity_faces;

/* Count a first-order face, a tension-limit face (thread-safe: the flux loop may run
 * under OpenMP). */
void mfm_count_first_order(void);
void mfm_count_cavity(void);

/* Print to stderr that the face between particles i and j has no finite flux: both IDs,
 * phases, particle states, the reconstructed (pL, uL, pR, uR) and first-order
 * (p_i, u_i, p_j, u_j) face states (normal velocities), and the step. The caller then
 * makes the accelerations NaN, which the engine's finite check turns into a clean stop
 * with a diagnostic snapshot. */
void mfm_report_failure(const struct particles *P, size_t i, size_t j, const double rec[4], const double first[4]);

#endif
