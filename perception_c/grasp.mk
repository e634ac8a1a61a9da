# perception_c/grasp.mk — issue 5: cloud filters, normals, suction grasp
# and pose, as the static library GRASP_LIB; its tests and its bench.
#
# A program that links GRASP_LIB links with $(CXX) (the Eigen shim) and
# adds $(GRASP_LINK) after it. pnc-perceive (perception_c/module.mk) links
# GRASP_LIB before the perception library, which cmd_grasp.o uses.

GRASP_SRC := \
	perception_c/voxel_index.c \
	perception_c/rigid3.c \
	perception_c/cloud_filter.c \
	perception_c/normals.c \
	perception_c/seal.c \
	perception_c/seam.c \
	perception_c/collide.c \
	perception_c/pose.c \
	perception_c/grasp.c \
	perception_c/cloud_ply.c \
	perception_c/eigen_shim.cpp
# The command and its montage use the perception library (issue 3), cJSON
# and the wire link; a program gets them only if it calls cmd_grasp().
GRASP_CMD_SRC := perception_c/cmd_grasp.c perception_c/grasp_montage.c \
	perception_c/target_cloud.c perception_c/pick_command.c
GRASP_LIB  := $(BUILD)/lib/libpnc_grasp.a
GRASP_LINK := $(LIBS_CCD) $(LIBS_CJSON) $(LIBS_MATH)
$(GRASP_LIB): $(call objs,$(GRASP_SRC) $(GRASP_CMD_SRC))

GRASP_TEST_COMMON := tests/grasp/synth.c

TESTS += $(BUILD)/tests/test_grasp_geometry
$(BUILD)/tests/test_grasp_geometry: $(call objs,tests/grasp/test_geometry.c $(GRASP_TEST_COMMON)) $(GRASP_LIB)
	@mkdir -p $(@D)
	$(CXX) $(LDFLAGS_ALL) -o $@ $^ $(GRASP_LINK) $(LIBS_CHECK)

TESTS += $(BUILD)/tests/test_grasp_select
$(BUILD)/tests/test_grasp_select: $(call objs,tests/grasp/test_select.c $(GRASP_TEST_COMMON)) $(GRASP_LIB)
	@mkdir -p $(@D)
	$(CXX) $(LDFLAGS_ALL) -o $@ $^ $(GRASP_LINK) $(LIBS_CHECK)

TESTS += $(BUILD)/tests/test_grasp_tube
$(BUILD)/tests/test_grasp_tube: $(call objs,tests/grasp/test_tube.c $(GRASP_TEST_COMMON)) $(GRASP_LIB)
	@mkdir -p $(@D)
	$(CXX) $(LDFLAGS_ALL) -o $@ $^ $(GRASP_LINK) $(LIBS_CHECK)

TESTS += $(BUILD)/tests/test_grasp_seam
$(BUILD)/tests/test_grasp_seam: $(call objs,tests/grasp/test_seam.c $(GRASP_TEST_COMMON)) $(GRASP_LIB)
	@mkdir -p $(@D)
	$(CXX) $(LDFLAGS_ALL) -o $@ $^ $(GRASP_LINK) $(LIBS_CHECK)

# cmd_grasp's --send uses the wire link: PROTOCOL_LIB joins the link line ($^).
$(BUILD)/bin/pnc-perceive: $(PROTOCOL_LIB)

# The real frames' click targets, through issue 3's pipeline (its library
# is defined after this fragment: named by path, linked with its flags).
TESTS += $(BUILD)/tests/test_grasp_real
$(BUILD)/tests/test_grasp_real: $(call objs,tests/grasp/test_real_frames.c) $(GRASP_LIB) \
    $(BUILD)/lib/libpnc_perception.a
	@mkdir -p $(@D)
	$(CXX) $(LDFLAGS_ALL) -o $@ $^ $(GRASP_LINK) $(PERCEPTION_LINK) $(LIBS_CHECK)

BENCHES += $(BUILD)/bench/bench_grasp
$(BUILD)/bench/bench_grasp: $(call objs,perception_c/bench_grasp.c) $(GRASP_LIB) \
    $(BUILD)/lib/libpnc_perception.a
	@mkdir -p $(@D)
	$(CXX) $(LDFLAGS_ALL) -o $@ $^ $(GRASP_LINK) $(PERCEPTION_LINK)

# pnc-perceive grasp's command line (needs pnc-perceive from module.mk).
TEST_SCRIPTS += tests/grasp/test_grasp_cli.sh

# grasp_run() allocates nothing; the counter replaces malloc, which the
# sanitizers own: plain builds only.
ifeq ($(SAN),)
TESTS += $(BUILD)/tests/test_grasp_noalloc
endif
$(BUILD)/tests/test_grasp_noalloc: $(call objs,tests/grasp/test_grasp_noalloc.c $(GRASP_TEST_COMMON)) $(GRASP_LIB)
	@mkdir -p $(@D)
	$(CXX) $(LDFLAGS_ALL) -o $@ $^ $(GRASP_LINK) $(LIBS_CHECK)
