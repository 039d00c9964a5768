# A firmware built without CMake, from generated/c/sources.mk alone (tests/codegen/backends/c/test_c_package.py):
#   make -f firmware.mk GENERATED_C=<generated/c> BUILD=<dir> PROGRAM=<main .c> LISTS="FLAPSYM_SOURCES ..."
# The program is linked from the sorted union of the named lists (each holds src/status.c: the sort keeps
# one copy), compiled with only what sources.mk gives: no other source, no other include path.
include $(GENERATED_C)/sources.mk

SOURCES := $(PROGRAM) $(sort $(foreach list,$(LISTS),$($(list))))
OBJECTS := $(addprefix $(BUILD)/,$(notdir $(SOURCES:.c=.o)))
CFLAGS := -std=c99 -O2 -Wall -Wextra -Wpedantic -Werror -I$(FLAPSYM_INCLUDE) $(EXTRA_CFLAGS)
vpath %.c $(sort $(dir $(SOURCES)))

$(BUILD)/program: $(OBJECTS)
	$(CC) $^ -lm -o $@

$(BUILD)/%.o: %.c | $(BUILD)
	$(CC) $(CFLAGS) -c $< -o $@

$(BUILD):
	mkdir -p $@
