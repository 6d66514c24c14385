# The README's two commands. Everything else is plain CMake.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: run test

# deps → configure Release → build → run the main job.
run:
	./scripts/deps.sh
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j$(JOBS) --target tessera
	./$(BUILD)/tessera generate torus --resolution 48 -o $(BUILD)/torus.off
	./$(BUILD)/tessera info $(BUILD)/torus.off

# deps → build → run every test.
test:
	./scripts/deps.sh
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j$(JOBS)
	ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS)
