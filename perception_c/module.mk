# perception_c/ — frames, preprocessing, FH segmentation, target (issue 3):
# libpnc_perception.a, pnc-perceive, their tests and the FH bench.
# The grasp stages (issue 5) come from perception_c/grasp.mk as GRASP_LIB,
# which is included before this fragment (empty until it exists).

PERCEPTION_SRC := perception_c/status.c perception_c/calib.c perception_c/params.c \
  perception_c/skeleton.c perception_c/frame.c perception_c/preprocess.c \
  perception_c/fh.c perception_c/support.c perception_c/arm_depth.c perception_c/target.c perception_c/pipeline.c perception_c/draw.c \
  perception_c/cli.c perception_c/cv_shim.cpp
PERCEPTION_LIB := $(BUILD)/lib/libpnc_perception.a
$(PERCEPTION_LIB): $(call objs,$(PERCEPTION_SRC))

# OpenCV contrib's GraphSegmentation, for the equivalence test and bench only.
XIMGPROC_SHIM_OBJ := $(call objs,perception_c/ximgproc_shim.cpp)

PERCEPTION_LINK = $(LIBS_OPENCV) $(LIBS_INIH) $(LIBS_MATH) -lstdc++

PERCEIVE_SRC := perception_c/main.c perception_c/cmd_segment.c perception_c/cmd_target.c \
  perception_c/cmd_run.c
BINS += $(BUILD)/bin/pnc-perceive
$(BUILD)/bin/pnc-perceive: $(call objs,$(PERCEIVE_SRC)) $(RUN_LIB) $(GRASP_LIB) $(PERCEPTION_LIB)
	@mkdir -p $(@D)
	$(CXX) $(LDFLAGS_ALL) -o $@ $^ $(RUN_LINK) $(GRASP_LINK) $(PERCEPTION_LINK)

PERCEPTION_TESTS := test_fh test_frame test_target test_support test_arm_depth
TESTS += $(addprefix $(BUILD)/tests/,$(PERCEPTION_TESTS))
$(BUILD)/tests/test_fh: $(call objs,tests/perception/test_fh.c tests/perception/testdata.c) \
    $(XIMGPROC_SHIM_OBJ) $(PERCEPTION_LIB)
$(BUILD)/tests/test_frame: $(call objs,tests/perception/test_frame.c tests/perception/testdata.c) \
    $(PERCEPTION_LIB)
$(BUILD)/tests/test_target: $(call objs,tests/perception/test_target.c tests/perception/testdata.c) \
    $(PERCEPTION_LIB)
$(BUILD)/tests/test_support: $(call objs,tests/perception/test_support.c) $(PERCEPTION_LIB)
$(BUILD)/tests/test_arm_depth: $(call objs,tests/perception/test_arm_depth.c) $(PERCEPTION_LIB)
$(addprefix $(BUILD)/tests/,$(PERCEPTION_TESTS)):
	@mkdir -p $(@D)
	$(CXX) $(LDFLAGS_ALL) -o $@ $^ $(LIBS_CHECK) $(PERCEPTION_LINK)

# The allocation counter replaces malloc, which the sanitizers own: plain
# builds only.
ifeq ($(SAN),)
TESTS += $(BUILD)/tests/test_noalloc
endif
$(BUILD)/tests/test_noalloc: $(call objs,tests/perception/test_noalloc.c tests/perception/testdata.c) \
    $(PERCEPTION_LIB)
	@mkdir -p $(@D)
	$(CXX) $(LDFLAGS_ALL) -o $@ $^ $(LIBS_CHECK) $(PERCEPTION_LINK)

BENCHES += $(BUILD)/bench/bench_fh
$(BUILD)/bench/bench_fh: $(call objs,perception_c/bench_fh.c) $(XIMGPROC_SHIM_OBJ) $(PERCEPTION_LIB)
	@mkdir -p $(@D)
	$(CXX) $(LDFLAGS_ALL) -o $@ $^ $(PERCEPTION_LINK)

TEST_SCRIPTS += tests/perception/test_cli.sh
