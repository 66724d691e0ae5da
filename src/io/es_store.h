/* es_store: HDF5 readers and writers of the stages' objects (the limit
 * cycle and its phase sensitivity), in the schemas of bin/limitcycle and
 * bin/prc. Errors name the input option and file. */
#ifndef ES_STORE_H
#define ES_STORE_H

#include "es_error.h"
#include "es_h5.h"
#include "es_limitcycle.h"
#include "es_prc.h"

/* Writes the cycle: datasets /phase [rad], /x [um], /y [um*omega], root
 * attributes T0, mu, x_max, floquet_exponent, n, closure. */
es_status es_store_write_cycle(es_h5 *h, const es_limitcycle *lc, es_err *err);
/* Writes the cycle and its Z: the cycle as es_store_write_cycle, datasets
 * /Zx [rad/um], /Zy [rad/(um*omega)], root attributes Omega0,
 * normalization_residual and the method's name. */
es_status es_store_write_prc(es_h5 *h, const es_limitcycle *lc, const es_prc *z,
                             const char *method, es_err *err);
/* Reads and checks (lengths, finiteness, the phase grid, x(0) = x_max) the
 * cycle from an open file of either schema; rtol is stored for the flow. No
 * force: files hold the bare oscillator. */
es_status es_store_read_cycle_h5(es_limitcycle *lc, es_h5 *h, double rtol, es_err *err);
/* Opens path as an output of bin/limitcycle and reads it. */
es_status es_store_read_cycle(es_limitcycle *lc, const char *path, double rtol, es_err *err);
/* Reads an output of bin/prc: the cycle and Z (lengths, Ω0 = 2π/T0, finite
 * values checked). rtol is stored with the cycle for its flow. */
es_status es_store_read_prc(const char *path, double rtol, es_limitcycle *lc, es_prc *z,
                            es_err *err);

#endif
