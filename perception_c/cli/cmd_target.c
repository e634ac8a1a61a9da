/* cmd_target.c — `pnc-perceive target`: steps 1–3 on one frame folder. */
#include <stdio.h>
#include <stdlib.h>

#include "perception_c/cli/cli.h"
#include "perception_c/cli/commands.h"
#include "perception_c/viz/draw.h"
#include "perception_c/pipeline/pipeline.h"
#include "perception_c/common/mkdir_p.h"
#include "perception_c/common/status.h"

static void usage(FILE *out)
{
    fputs("usage: pnc-perceive target FRAME_DIR [--target-pixel u,v] [--out DIR] [options]\n"
          "Finds what the person points at (SPEC.md step 3, erratum E7): the segment\n"
          "hit by the left-arm ray of skeleton.skeleton, or the segment of a clicked\n"
          "pixel. Prints segment=, p_raw=, p_extended=, hit_px=, hit_cam_m=,\n"
          "hit_robot_m=, bbox=, the grown object's object=, object_tries=,\n"
          "object_bbox=, snapped_deg= when the ray or pixel met a hole and the\n"
          "nearest object pixel within the miss cone was taken, and split_px= when\n"
          "the hit segment was joined to the person and cut to its part off the body,\n"
          "tip_trim_m= when an object at the fingertip was cut off the arm's end;\n"
          "writes DIR/labels.png, DIR/segments.png and\n"
          "DIR/target.png (ray, hit, segment and its box drawn).\n"
          "  --target-pixel u,v    use this pixel instead of the skeleton\n"
          "  --ray elbow|eye|arm|arm_depth\n"
          "                        elbow-wrist ray (thesis), head-fingertip ray, the\n"
          "                        line fitted through the arm's joints, or the axis\n"
          "                        of the arm's own depth points (default)\n"
          "  --skeleton-frame N    frame of skeleton.skeleton to use (default 0)\n",
          out);
    cli_print_common_help(out);
    cli_print_exit_codes(out);
}

int cmd_target(int argc, char **argv)
{
    char err[512];
    cli_opts o;
    int rc = cli_begin(argc, argv, NULL, usage, &o);
    if (rc >= 0) return rc;
    frame *f = frame_create();
    pipeline *pl = pipeline_create(&o.params);
    if (!f || !pl) {
        rc = PNC_E_INTERNAL;
        snprintf(err, sizeof err, "out of memory");
        goto done;
    }
    if ((rc = cli_load_frame(&o, f, err, sizeof err))) goto done;
    if ((rc = pipeline_segment(pl, f, err, sizeof err))) goto done;
    target_result r;
    rc = pipeline_target(pl, o.has_pixel ? o.pixel : NULL, &r, err, sizeof err);
    const pipeline_timing *tm = pipeline_timings(pl);
    printf("segments=%d\npreprocess_ms=%.3f\nsegment_ms=%.3f\ntarget_ms=%.3f\n",
           pipeline_stats(pl)->n_segments, tm->preprocess_ms, tm->segment_ms, tm->target_ms);
    if (rc) goto done;
    static const char *const ray_names[] = { "elbow", "eye", "arm", "arm_depth" };
    printf("ray=%s\nsegment=%d\np_raw=%zu\np_extended=%zu\nhit_px=%d,%d\n",
           r.ray_kind == TARGET_FROM_PIXEL ? "pixel" : ray_names[r.ray_kind], r.segment, r.n_raw,
           r.n_extended, r.hit_u, r.hit_v);
    if (r.ray_note[0]) printf("ray_note=%s\n", r.ray_note);
    if (r.snapped) printf("snapped_deg=%.2f\n", r.snap_deg);
    if (r.split_px > 0) printf("split_px=%ld\n", r.split_px);
    if (r.tip_trim_m > 0) printf("tip_trim_m=%.4f\n", r.tip_trim_m);
    if (r.object) printf("object=%zu\nobject_tries=%d\nobject_bbox=%d,%d,%d,%d\n", r.n_object, r.object_tries,
                         r.object_bbox[0], r.object_bbox[1], r.object_bbox[2], r.object_bbox[3]);
    if (r.ray_kind == TARGET_RAY_ARM_DEPTH) printf("arm_points=%d\n", r.arm_points);
    printf("hit_cam_m=%.4f,%.4f,%.4f\nhit_robot_m=%.4f,%.4f,%.4f\nbbox=%d,%d,%d,%d\n",
           r.hit_cam[0], r.hit_cam[1], r.hit_cam[2], r.hit_robot[0], r.hit_robot[1],
           r.hit_robot[2], r.bbox[0], r.bbox[1], r.bbox[2], r.bbox[3]);
    if (o.out_dir) {
        if ((rc = pnc_mkdir_p(o.out_dir, err, sizeof err))) goto done;
        if ((rc = draw_write_segmentation(o.out_dir, pipeline_labels(pl), f->width, f->height, err,
                                          sizeof err)))
            goto done;
        rc = draw_write_target(o.out_dir, pipeline_frame(pl), pipeline_labels(pl), &r, err,
                               sizeof err);
    }
done:
    if (rc) fprintf(stderr, "pnc-perceive: %s\n", err);
    pipeline_destroy(pl);
    frame_destroy(f);
    return rc;
}
