/* cloud_filter.h — from the target's two clouds to a clean object cloud.
 *
 * SPEC.md steps 4 and 5: the thesis's two-cloud filter (Figure 33), a
 * connected variant that removes the supporting plane first, statistical
 * outlier removal (erratum E4) and the uniformity filter (Equation 3, as
 * SPEC.md reads it). Every filter writes the indices of the points it
 * keeps, in input order, and returns how many; none allocates: the work
 * buffers live in a cloud_filter made once for the largest cloud.
 */
#ifndef PNC_CLOUD_FILTER_H
#define PNC_CLOUD_FILTER_H

#include "perception_c/grasp/voxel_index.h"

#include <stdint.h>

typedef struct cloud_filter cloud_filter;

/* NULL on allocation failure. */
cloud_filter *cloud_filter_create(int cap);
void cloud_filter_destroy(cloud_filter *cf);

/* Thesis Figure 33: keep the points of ext within alpha = mu - sigma_k
 * sigma of the centroid of raw, mu and sigma being the mean and standard
 * deviation of the distances of raw to that centroid (sigma_k = 0.5). */
int cloud_two_cloud_thesis(const float (*raw)[3], int n_raw, const float (*ext)[3], int n_ext,
                           float sigma_k, int *keep);

typedef struct {
    float plane_dist_m;     /* a point this close to the supporting plane is on it */
    int   plane_iters;      /* RANSAC hypotheses */
    float plane_min_frac;   /* the plane must hold this share of the non-segment points */
    float connect_m;        /* growth step: neighbours this close are connected */
    float radius_sigma_k;   /* growth stops beyond mu + k sigma of raw's centroid distances; 0: no limit */
    float view_m[3];        /* the camera origin in the clouds' frame (orients the plane) */
    float up[3];            /* the world's up in the clouds' frame; zero: unknown */
    float up_max_deg;       /* with up known: the plane's normal within this of it */
    const float *support;   /* the supporting plane, n . x + d = 0, if known (the whole
                               frame's, target.h); NULL: fitted to ext */
} cloud_connected_params;

/* The better variant: take the supporting plane p->support when given,
 * else fit it (RANSAC, least-squares
 * refined) to the points of ext that are not in raw; drop ext's points on
 * or beyond it, then keep the points connected to raw through chains of
 * steps <= connect_m. With up known, the supporting plane is the lowest
 * near-horizontal plane holding enough points, under raw's centroid (so a
 * box's own top face is never taken for the table). raw's points are
 * found in ext by position; raw's
 * points on the plane are kept when most of raw lies on it (a flat
 * object). plane (may be NULL) gets n.x + d = 0, n toward the viewpoint,
 * all zero when no plane was found. */
int cloud_two_cloud_connected(cloud_filter *cf, const float (*raw)[3], int n_raw,
                              const float (*ext)[3], int n_ext,
                              const cloud_connected_params *p, float plane[4], int *keep);

/* The same seeded with the target's object (target.h): bit 0 of object[i]
 * marks ext's points on it, bit 1 those in the segment's box, bit 2 the
 * object's points its growth added to the segment. The points with bit 0
 * are the seeds in place of raw, the plane is fitted to the others, growth
 * never reaches a point with neither bit, and a point with bit 2 is not
 * dropped with the plane (the growth already kept off the support planes,
 * support.h, whose band is narrower: the plane's would cut a flat piece
 * of the object lying on it, a wrap, a second time). */
int cloud_two_cloud_object(cloud_filter *cf, const float (*raw)[3], int n_raw,
                           const float (*ext)[3], int n_ext, const uint8_t *object,
                           const cloud_connected_params *p, float plane[4], int *keep);

/* Erratum E4 (PCL's StatisticalOutlierRemoval): d_i = mean distance to
 * the k nearest other points; keep d_i <= mu + n_sigma sigma. */
int cloud_sor(cloud_filter *cf, const float (*pts)[3], int n, int k, float n_sigma,
              float cell_m, int *keep);

/* Greedy uniformity filter: a point is kept unless a point kept before it
 * lies closer than d_min_m. d_min_m <= 0 keeps everything. */
int cloud_uniform(cloud_filter *cf, const float (*pts)[3], int n, float d_min_m, int *keep);

/* out[i] = in[keep[i]] for i < n_keep. */
void cloud_gather(const float (*in)[3], const int *keep, int n_keep, float (*out)[3]);

/* Least-squares plane through pts (smallest eigenvector of the
 * covariance). Returns 0 and n.x + d = 0 in plane, rms residual in *rms;
 * -1 with fewer than 3 points. */
int cloud_fit_plane(const float (*pts)[3], int n, float plane[4], float *rms);

#endif
