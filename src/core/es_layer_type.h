/* es_layer_type: the elastic layer on a rigid base (es_layer, doc/layer.md)
 * as a substrate type (es_substrate.h, doc/substrate.md): thin adapters over
 * es_layer's Chebyshev table of K, which is built once per (h, σ, ν, base)
 * at E = 1 kPa (every kernel is ∝ 1/E: E is a prefactor) and shared.
 *
 * Ownership. The tables live in a registry of this module, one per
 * (h, σ, ν, base), from the first es_layer_substrate_init that asks for it
 * until es_layer_substrate_release_all (or the end of the process); an
 * es_substrate's state points to its table and is borrowed by every copy.
 * The registry and the tables are thread-safe: panels the first request did
 * not build are added on first use under the table's lock, with the same
 * bits whenever and wherever they are built (es_layer.h). */
#ifndef ES_LAYER_TYPE_H
#define ES_LAYER_TYPE_H

#include "es_error.h"
#include "es_layer.h"
#include "es_substrate.h"

/* The table tolerance: relative to |K(0)| (es_layer_table_build). */
#define ES_LAYER_TYPE_TOL 1e-12

extern const es_substrate_type es_layer_type;

/* Fills s with the layer of thickness h [µm] on base, σ [µm], ν, E [kPa];
 * h = +inf gives the half-space (es_greens_halfspace, no table). The table
 * comes from the registry (built on the first request for its (h, σ, ν,
 * base), panels up to rmax [µm] now, the others on first use). ES_EINVAL
 * naming the quantity for a bad medium or rmax beyond es_layer_range;
 * ES_ENOMEM; ES_EFAIL if a panel cannot be fitted. s is the half-space of
 * (σ, ν, E) on error. */
es_status es_layer_substrate_init(es_substrate *s, double sigma, double nu, double E, double h,
                                  es_layer_base base, double rmax, es_err *err);
/* The layer medium of s (its E included). */
es_layer_medium es_layer_substrate_medium(const es_substrate *s);
/* The table behind s (at E = 1 kPa), NULL if s is not a layer. */
const es_layer_table *es_layer_substrate_table(const es_substrate *s);
/* Frees every table of the registry. Only when no substrate refers to one
 * (the end of a test; leak checks). */
void es_layer_substrate_release_all(void);

#endif
