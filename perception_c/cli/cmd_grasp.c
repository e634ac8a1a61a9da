/* cmd_grasp.c — `pnc-perceive grasp`: the whole path on one frame folder,
 * from the frame to the pose (SPEC.md steps 1-9), optionally sent to the
 * controller as a PICK.
 *
 * The grasp options (--json, --ignore-reach, --forbid, --send, --baseline)
 * are taken out of argv here; the rest goes to the shared parser (cli.h).
 */
#include <cJSON.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "perception_c/cli/cli.h"
#include "perception_c/grasp/cloud_ply.h"
#include "perception_c/cli/commands.h"
#include "perception_c/grasp/grasp.h"
#include "perception_c/viz/grasp_montage.h"
#include "perception_c/command/pick_command.h"
#include "perception_c/grasp/target_cloud.h"
#include "perception_c/pipeline/pipeline.h"
#include "perception_c/common/mkdir_p.h"
#include "perception_c/common/status.h"
#include "protocol/wire.h"
#include "protocol/wire_link.h"

#define MAX_FORBID 32
#define MAX_ARGS 256

static void usage(FILE *out)
{
    fputs("usage: pnc-perceive grasp FRAME_DIR [--target-pixel u,v] --out DIR [--json]\n"
          "         [--forbid x,y,z,r]... [--ignore-reach] [--send HOST:PORT] [--baseline thesis]\n"
          "From the frame to the suction grasp and the pose (SPEC.md steps 1-9): target\n"
          "clouds, filters, robot frame, normals, candidates, seal/angle/reach/collision\n"
          "checks, pose. Prints contact_mm=, approach_mm=, quat=, normal=, scores and the\n"
          "candidates dropped; writes DIR/montage.png and DIR/cloud.ply (robot frame, m).\n"
          "  --json                one JSON object on stdout instead of key=value lines\n"
          "  --forbid x,y,z,r      exclude the ball at x,y,z (robot frame, mm) of radius r mm\n"
          "                        (repeatable; the retry protocol)\n"
          "  --ignore-reach        skip the workspace, reach and approach-angle checks\n"
          "                        (frames recorded with another set-up)\n"
          "  --send HOST:PORT      send the PICK (docs/protocol.md), print ACK/NACK and RESULT\n"
          "  --key-file FILE       with --send: the controller's MAC key (docs/security.md)\n"
          "  --baseline thesis     the thesis's grasp options (grasp_params.h) instead of ours\n"
          "  --target-pixel u,v    use this pixel instead of the skeleton\n",
          out);
    cli_print_common_help(out);
    cli_print_exit_codes(out);
    fputs(" 11 nothing left of the target after the cloud filters\n"
          " 12 every grasp candidate was rejected (see the reasons printed)\n"
          " 13 --send: cannot connect, timeout or connection lost\n"
          " 14 --send: the controller refused the PICK (NACK)\n"
          " 15 --send: the pick did not succeed (RESULT other than PICKED_BINNED)\n",
          out);
}

typedef struct {
    int json, ignore_reach, thesis;
    const char *send;
    const char *key_file;
    grasp_forbid forbid[MAX_FORBID];
    int n_forbid;
} grasp_opts;

static int parse_forbid(const char *s, grasp_forbid *f)
{
    double v[4];
    char *end;
    for (int i = 0; i < 4; i++) {
        if (i > 0) {
            if (*s != ',') return -1;
            s++;
        }
        errno = 0;
        v[i] = strtod(s, &end);
        if (end == s || errno || v[i] != v[i] || v[i] > 1e6 || v[i] < -1e6) return -1;
        s = end;
    }
    if (*s || v[3] <= 0) return -1;
    for (int a = 0; a < 3; a++)
        f->c_m[a] = (float)(v[a] * 1e-3);
    f->r_m = (float)(v[3] * 1e-3);
    return 0;
}

/* Takes the grasp options out of argv into go; the rest to rest[]. */
static int split_args(int argc, char **argv, grasp_opts *go, char **rest, int *n_rest,
                      char *err, size_t err_len)
{
    memset(go, 0, sizeof *go);
    if (argc > MAX_ARGS) {
        snprintf(err, err_len, "grasp: too many arguments");
        return PNC_E_USAGE;
    }
    *n_rest = 0;
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        const char *val = NULL;
        int takes = 0;
        if (i > 0 && (strcmp(a, "--json") == 0)) { go->json = 1; continue; }
        if (i > 0 && (strcmp(a, "--ignore-reach") == 0)) { go->ignore_reach = 1; continue; }
        const char *names[] = { "--forbid", "--send", "--baseline", "--key-file" };
        for (int k = 0; k < 4 && i > 0; k++) {
            size_t l = strlen(names[k]);
            if (strncmp(a, names[k], l) == 0 && (a[l] == 0 || a[l] == '=')) {
                takes = k + 1;
                if (a[l] == '=') val = a + l + 1;
                else if (i + 1 < argc) val = argv[++i];
                else {
                    snprintf(err, err_len, "grasp: option %s needs a value", names[k]);
                    return PNC_E_USAGE;
                }
            }
        }
        if (takes == 1) {
            if (go->n_forbid == MAX_FORBID) {
                snprintf(err, err_len, "grasp: more than %d --forbid", MAX_FORBID);
                return PNC_E_USAGE;
            }
            if (parse_forbid(val, &go->forbid[go->n_forbid])) {
                snprintf(err, err_len, "grasp: --forbid '%s' is not x,y,z,r (mm, r > 0)", val);
                return PNC_E_USAGE;
            }
            go->n_forbid++;
        } else if (takes == 2) {
            go->send = val;
        } else if (takes == 3) {
            if (strcmp(val, "thesis") != 0) {
                snprintf(err, err_len, "grasp: --baseline '%s' is not 'thesis'", val);
                return PNC_E_USAGE;
            }
            go->thesis = 1;
        } else if (takes == 4) {
            go->key_file = val;
        } else {
            rest[(*n_rest)++] = argv[i];
        }
    }
    rest[*n_rest] = NULL;
    return PNC_OK;
}

static cJSON *vec3_mm(const float v[3])
{
    double d[3] = { v[0] * 1e3, v[1] * 1e3, v[2] * 1e3 };
    return cJSON_CreateDoubleArray(d, 3);
}

static cJSON *vec3(const float v[3])
{
    double d[3] = { v[0], v[1], v[2] };
    return cJSON_CreateDoubleArray(d, 3);
}

static void print_json(const char *dir, const target_result *t, const grasp_result *r,
                       const grasp_params *gp, int thesis, const pipeline_timing *tm,
                       const char *send_note)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "frame", dir);
    cJSON_AddStringToObject(o, "status", grasp_status_name(r->status));
    if (r->status != PNC_OK)
        cJSON_AddStringToObject(o, "error", r->err);
    cJSON_AddStringToObject(o, "options", thesis ? "thesis" : "default");
    cJSON *tg = cJSON_AddObjectToObject(o, "target");
    cJSON_AddNumberToObject(tg, "segment", t->segment);
    int hit[2] = { t->hit_u, t->hit_v };
    cJSON_AddItemToObject(tg, "hit_px", cJSON_CreateIntArray(hit, 2));
    if (t->snapped) cJSON_AddNumberToObject(tg, "snapped_deg", t->snap_deg);
    if (t->split_px > 0) cJSON_AddNumberToObject(tg, "split_px", (double)t->split_px);
    if (t->tip_trim_m > 0) cJSON_AddNumberToObject(tg, "tip_trim_m", t->tip_trim_m);
    if (t->object) {
        cJSON_AddNumberToObject(tg, "object", (double)t->n_object);
        cJSON_AddNumberToObject(tg, "object_tries", t->object_tries);
    }
    cJSON_AddItemToObject(tg, "bbox", cJSON_CreateIntArray(t->bbox, 4));
    if (r->status == PNC_OK) {
        cJSON_AddItemToObject(o, "contact_mm", vec3_mm(r->contact_m));
        cJSON_AddItemToObject(o, "approach_mm", vec3_mm(r->approach_m));
        cJSON_AddItemToObject(o, "quaternion", cJSON_CreateDoubleArray(r->quat, 4));
        cJSON_AddItemToObject(o, "normal", vec3(r->normal));
        cJSON *sc = cJSON_AddObjectToObject(o, "scores");
        cJSON_AddNumberToObject(sc, "t2", r->score);
        cJSON_AddNumberToObject(sc, "centre_dist_mm", r->centre_dist_m * 1e3);
        cJSON_AddNumberToObject(sc, "seal_rms_mm", r->seal_rms_m * 1e3);
        cJSON_AddNumberToObject(sc, "seal_coverage", r->seal_coverage);
        cJSON_AddStringToObject(sc, "seal", grasp_seal_name(r->seal));
    }
    cJSON_AddItemToObject(o, "centre_mm", vec3_mm(r->centre_m));
    cJSON_AddStringToObject(o, "centre", gp->suction.select.centre == GRASP_CENTRE_BBOX ? "bbox" : "centroid");
    cJSON *cd = cJSON_AddObjectToObject(o, "candidates");
    cJSON_AddNumberToObject(cd, "tried", r->n_tried);
    cJSON *rj = cJSON_AddObjectToObject(cd, "rejected");
    for (int k = 0; k < GRASP_REJ_COUNT; k++)
        cJSON_AddNumberToObject(rj, grasp_reject_name(k), r->n_rejected[k]);
    cJSON *dr = cJSON_AddArrayToObject(cd, "dropped");
    for (int k = 0; k < r->n_recorded; k++) {
        cJSON *e = cJSON_CreateObject();
        cJSON_AddStringToObject(e, "reason", grasp_reject_name(r->rejected[k].reason));
        cJSON_AddItemToObject(e, "point_mm", vec3_mm(r->rejected[k].p_m));
        cJSON_AddItemToObject(e, "normal", vec3(r->rejected[k].n));
        cJSON_AddNumberToObject(e, "value", r->rejected[k].value);
        cJSON_AddItemToArray(dr, e);
    }
    cJSON *cl = cJSON_AddObjectToObject(o, "cloud");
    cJSON_AddNumberToObject(cl, "raw", r->n_raw);
    cJSON_AddNumberToObject(cl, "extended", r->n_ext);
    cJSON_AddNumberToObject(cl, "two_cloud", r->n_filtered);
    cJSON_AddNumberToObject(cl, "sor", r->n_sor);
    cJSON_AddNumberToObject(cl, "final", r->n_cloud);
    cJSON_AddBoolToObject(cl, "plane", r->have_plane);
    cJSON *ms = cJSON_AddObjectToObject(o, "timing_ms");
    cJSON_AddNumberToObject(ms, "preprocess", tm->preprocess_ms);
    cJSON_AddNumberToObject(ms, "segment", tm->segment_ms);
    cJSON_AddNumberToObject(ms, "target", tm->target_ms);
    for (int k = 0; k < GRASP_STAGE_COUNT; k++)
        cJSON_AddNumberToObject(ms, grasp_stage_name(k), r->stage_ms[k]);
    if (send_note)
        cJSON_AddStringToObject(o, "send", send_note);
    char *s = cJSON_PrintUnformatted(o);
    if (s) {
        puts(s);
        free(s);
    }
    cJSON_Delete(o);
}

static void print_kv(const target_result *t, const grasp_result *r, const pipeline_timing *tm)
{
    printf("segment=%d\nhit_px=%d,%d\nbbox=%d,%d,%d,%d\n", t->segment, t->hit_u, t->hit_v,
           t->bbox[0], t->bbox[1], t->bbox[2], t->bbox[3]);
    if (t->snapped) printf("snapped_deg=%.2f\n", t->snap_deg);
    if (t->split_px > 0) printf("split_px=%ld\n", t->split_px);
    if (t->tip_trim_m > 0) printf("tip_trim_m=%.4f\n", t->tip_trim_m);
    if (t->object) printf("object=%zu\nobject_tries=%d\n", t->n_object, t->object_tries);
    printf("cloud_raw=%d\ncloud_extended=%d\ncloud_two_cloud=%d\ncloud_sor=%d\ncloud_final=%d\n",
           r->n_raw, r->n_ext, r->n_filtered, r->n_sor, r->n_cloud);
    printf("status=%s\n", grasp_status_name(r->status));
    if (r->status == PNC_OK) {
        printf("contact_mm=%.1f,%.1f,%.1f\n", r->contact_m[0] * 1e3, r->contact_m[1] * 1e3, r->contact_m[2] * 1e3);
        printf("approach_mm=%.1f,%.1f,%.1f\n", r->approach_m[0] * 1e3, r->approach_m[1] * 1e3, r->approach_m[2] * 1e3);
        printf("quat=%.6f,%.6f,%.6f,%.6f\n", r->quat[0], r->quat[1], r->quat[2], r->quat[3]);
        printf("normal=%.4f,%.4f,%.4f\n", r->normal[0], r->normal[1], r->normal[2]);
        printf("t2=%.4f\ncentre_dist_mm=%.1f\nseal=%s\nseal_rms_mm=%.2f\nseal_coverage=%.2f\n", r->score,
               r->centre_dist_m * 1e3, grasp_seal_name(r->seal), r->seal_rms_m * 1e3, r->seal_coverage);
    }
    printf("candidates_tried=%d\n", r->n_tried);
    for (int k = 0; k < GRASP_REJ_COUNT; k++)
        printf("rejected_%s=%d\n", grasp_reject_name(k), r->n_rejected[k]);
    printf("preprocess_ms=%.3f\nsegment_ms=%.3f\ntarget_ms=%.3f\n", tm->preprocess_ms,
           tm->segment_ms, tm->target_ms);
    for (int k = 0; k < GRASP_STAGE_COUNT; k++)
        printf("%s_ms=%.3f\n", grasp_stage_name(k), r->stage_ms[k]);
}

/* --send: PICK at the approach pose; prints the answers. Returns an exit code. */
static int send_pick(const char *hostport, const char *key_file, const grasp_result *r,
                     const grasp_params *gp, int quiet, char *note, size_t note_len)
{
    char host[256];
    int port;
    if (cli_parse_hostport(hostport, host, sizeof host, &port)) {
        snprintf(note, note_len, "--send '%s' is not HOST:PORT", hostport);
        return PNC_E_USAGE;
    }
    wire_link_config lc;
    wire_link_config_default(&lc);
    if (key_file) {
        int krc = cli_read_key_file(key_file, &lc.key, note, note_len);
        if (krc) return krc;
    }
    wire_link l;
    wire_link_init(&l, &lc);
    char err[256];
    if (wire_link_connect(&l, host, port, err, sizeof err) != LINK_OK) {
        snprintf(note, note_len, "send: %s", err);
        return PNC_E_LINK;
    }
    wire_msg cmd, reply, result;
    pick_command_from_grasp(r, gp, 0, &cmd);
    int rc = PNC_OK;
    link_status ls = wire_link_command(&l, &cmd, &reply);
    if (ls == LINK_NACKED) {
        snprintf(note, note_len, "NACK %s", wire_status_name(reply.u.nack.reason));
        rc = PNC_E_NACK;
    } else if (ls != LINK_OK) {
        snprintf(note, note_len, "send: no answer to PICK (%s)", ls == LINK_TIMEOUT ? "timeout" : "connection lost");
        rc = PNC_E_LINK;
    } else {
        if (!quiet) printf("ack=%u\n", reply.u.ack.ref_seq);
        ls = wire_link_wait_result(&l, cmd.seq, &result);
        if (ls != LINK_OK) {
            snprintf(note, note_len, "ACK, then no RESULT (%s)", ls == LINK_TIMEOUT ? "timeout" : "connection lost");
            rc = PNC_E_LINK;
        } else {
            snprintf(note, note_len, "ACK, RESULT %s contact_mm=%.1f,%.1f,%.1f",
                     wire_outcome_name(result.u.result.outcome), result.u.result.contact_mm[0],
                     result.u.result.contact_mm[1], result.u.result.contact_mm[2]);
            if (result.u.result.outcome != WIRE_OUT_PICKED_BINNED)
                rc = PNC_E_PICK_FAILED;
        }
    }
    wire_link_close(&l);
    if (!quiet) printf("send=%s\n", note);
    return rc;
}

int cmd_grasp(int argc, char **argv)
{
    char err[512];
    grasp_opts go;
    char *rest[MAX_ARGS + 1];
    int n_rest;
    int rc = split_args(argc, argv, &go, rest, &n_rest, err, sizeof err);
    if (rc) {
        fprintf(stderr, "pnc-perceive: %s\n", err);
        return rc;
    }
    cli_opts o;
    rc = cli_parse(n_rest, rest, NULL, &o, err, sizeof err);
    if (rc) {
        fprintf(stderr, "pnc-perceive: %s\n", err);
        return rc;
    }
    if (o.help) {
        usage(stdout);
        return PNC_OK;
    }
    if (!o.out_dir) {
        fprintf(stderr, "pnc-perceive: grasp: --out DIR is required (see --help)\n");
        return PNC_E_USAGE;
    }
    grasp_params gp = o.params.grasp;
    if (go.thesis)
        grasp_params_thesis(&gp);
    if (grasp_params_check(&gp, err, sizeof err) != 0) {
        fprintf(stderr, "pnc-perceive: grasp parameters: %s\n", err);
        return PNC_E_CONFIG;
    }

    frame *f = frame_create();
    pipeline *pl = pipeline_create(&o.params);
    grasp_ctx *g = NULL;
    target_cloud tc = { 0 };
    uint8_t *scratch = NULL;
    if (!f || !pl) {
        rc = PNC_E_INTERNAL;
        snprintf(err, sizeof err, "out of memory");
        goto done;
    }
    if ((rc = cli_load_frame(&o, f, err, sizeof err))) goto done;
    if ((rc = pipeline_segment(pl, f, err, sizeof err))) goto done;
    target_result t;
    if ((rc = pipeline_target(pl, o.has_pixel ? o.pixel : NULL, &t, err, sizeof err))) goto done;

    size_t np = (size_t)f->width * f->height;
    /* One frame: the context sized for this target's clouds. */
    size_t n_ctx = t.n_extended > t.n_raw ? t.n_extended : t.n_raw;
    g = grasp_ctx_create((int)(n_ctx > 0 ? n_ctx : 1));
    scratch = malloc(grasp_montage_scratch_size(f->width, f->height));
    if (!g || target_cloud_reserve(&tc, np) || !scratch) {
        rc = PNC_E_INTERNAL;
        snprintf(err, sizeof err, "out of memory");
        goto done;
    }
    grasp_input in;
    target_cloud_fill(&tc, &t, f, &in);   /* grey from the colour as loaded */
    in.forbid = go.forbid;
    in.n_forbid = go.n_forbid;
    in.ignore_reach = go.ignore_reach;
    rigid3 T;
    const frame *pf = pipeline_frame(pl);
    memcpy(T.R, pf->T_robot_cam.R, sizeof T.R);
    memcpy(T.t, pf->T_robot_cam.t, sizeof T.t);
    grasp_result r;
    int gs = grasp_run(g, &gp, &T, &in, &r);

    char note[320] = "";
    int send_rc = PNC_OK;
    if (gs == PNC_OK && go.send)
        send_rc = send_pick(go.send, go.key_file, &r, &gp, go.json, note, sizeof note);
    if (go.json)
        print_json(o.frame_dir, &t, &r, &gp, go.thesis, pipeline_timings(pl), go.send && gs == PNC_OK ? note : NULL);
    else
        print_kv(&t, &r, pipeline_timings(pl));

    if ((rc = pnc_mkdir_p(o.out_dir, err, sizeof err))) goto done;
    char path[4200];
    if (r.n_cloud > 0) {
        snprintf(path, sizeof path, "%s/cloud.ply", o.out_dir);
        if (cloud_write_ply(path, r.cloud, r.normals, r.n_cloud, err, sizeof err)) {
            rc = PNC_E_INTERNAL;
            goto done;
        }
    }
    snprintf(path, sizeof path, "%s/montage.png", o.out_dir);
    if ((rc = grasp_montage_write(path, pf, pipeline_labels(pl), &t, &r, &T, scratch, err, sizeof err)))
        goto done;

    rc = gs == PNC_OK ? send_rc : gs;
    if (gs != PNC_OK)
        snprintf(err, sizeof err, "%s: %s", o.frame_dir, r.err);
    else if (send_rc != PNC_OK)
        snprintf(err, sizeof err, "%s", note);
done:
    if (rc) fprintf(stderr, "pnc-perceive: %s\n", err);
    free(scratch);
    target_cloud_free(&tc);
    grasp_ctx_destroy(g);
    pipeline_destroy(pl);
    frame_destroy(f);
    return rc;
}
