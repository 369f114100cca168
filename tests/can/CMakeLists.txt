# Drive protocol: codec, configuration, DBC agreement, bus load, candump parsing, tools.
llrr_add_test(NAME can_codec_test
  SOURCES codec_test.cpp malformed_frames_test.cpp sequence_test.cpp can_config_test.cpp sdo_test.cpp
  LIBS llrr_can_protocol LABELS can)
llrr_add_test(NAME can_dbc_test SOURCES dbc_agreement_test.cpp dbc_reader.cpp LIBS llrr_candump LABELS can)
llrr_add_test(NAME can_load_test SOURCES bus_load_test.cpp LIBS llrr_can_protocol nlohmann_json::nlohmann_json
              llrr_test_run_command LABELS can)
llrr_add_test(NAME can_candump_test SOURCES candump_line_test.cpp LIBS llrr_candump LABELS can)
llrr_add_test(NAME can_candecode_tool_test SOURCES candecode_tool_test.cpp
              LIBS nlohmann_json::nlohmann_json llrr_test_run_command LABELS can)
# The tool tests run the executables: building the test builds them.
add_dependencies(can_load_test llrr-canload)
add_dependencies(can_candecode_tool_test llrr-candecode)

include(${LLRR_ROOT}/tests/fuzz/fuzz_ci.cmake)
