// can.yaml loading: the shipped boards, derived and overridden ids, and rejected files whose
// errors name file, key, value and range.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "hal/can_protocol/can_config.h"
#include "sim/yaml/config_reader.h"

namespace llrr::hal {
namespace {

namespace fs = std::filesystem;
const std::string kRoot = LLRR_SOURCE_DIR;

CanConfig from_text(const std::string& text) {
  sim::yaml::ConfigReader r = sim::yaml::ConfigReader::load_string(text, "test.yaml");
  CanConfig c;
  visit_can_config(r, c);
  return c;
}

std::string error_of(const std::string& text) {
  try {
    from_text(text);
  } catch (const sim::yaml::ConfigError& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(CanConfig, ShippedBoardsLoadWithTheCiA301Defaults) {
  for (const char* board : {"llrr-controller", "vcan-bench"}) {
    const CanConfig c = load_can_config(kRoot + "/boards/" + board + "/can.yaml");
    EXPECT_EQ(c.bitrate_bps, 1'000'000);
    EXPECT_EQ(c.command_id, 0x200u);
    EXPECT_FALSE(c.sync_enabled);
    for (std::size_t j = 0; j < kJointCount; ++j) {
      EXPECT_EQ(c.drives[j].node_id, j + 1);
      EXPECT_EQ(c.drives[j].feedback_id, 0x181 + j);
      EXPECT_EQ(c.drives[j].emcy_id, 0x081 + j);
      EXPECT_EQ(c.drives[j].heartbeat_id, 0x701 + j);
      EXPECT_EQ(c.drives[j].joint_sensor_id, 0x281 + j);  // TPDO2
      EXPECT_EQ(c.drives[j].sdo_request_id, 0x601 + j);
      EXPECT_EQ(c.drives[j].sdo_response_id, 0x581 + j);
    }
    // The robot's consumer time; the bench's is loose (its can.yaml says why).
    EXPECT_EQ(c.heartbeat_consumer_ms, std::string(board) == "vcan-bench" ? 1000 : 250) << board;
    EXPECT_EQ(c.joint_sensor_period_cycles, 5);
    EXPECT_EQ(c.emcy_inhibit_ms, 100);
    EXPECT_EQ(check_can_ids(c), nullptr);
  }
}

TEST(CanConfig, IdsFollowNodeIdsUnlessOverridden) {
  const CanConfig c = from_text(
      "drives:\n  hip: {node_id: 10}\n  knee: {node_id: 11, feedback_id: 0x300}\n  ankle: {node_id: 12}\n"
      "heartbeat_period_ms: 50\nsync: {enabled: true, id: 0x081}\n");
  EXPECT_EQ(c.drives[0].feedback_id, 0x18Au);
  EXPECT_EQ(c.drives[0].emcy_id, 0x08Au);
  EXPECT_EQ(c.drives[1].feedback_id, 0x300u);
  EXPECT_EQ(c.drives[1].heartbeat_id, 0x70Bu);
  EXPECT_EQ(c.heartbeat_period_ms, 50);
  EXPECT_TRUE(c.sync_enabled);
  EXPECT_EQ(c.sync_id, 0x081u);
  EXPECT_EQ(c.drives[2].joint_sensor_id, 0x28Cu);
}

TEST(CanConfig, HeartbeatConsumerAndSdoIdsAreReadAndChecked) {
  EXPECT_EQ(from_text("heartbeat_consumer_ms: 0\n").heartbeat_consumer_ms, 0) << "0: off";
  const std::string e = error_of("heartbeat_period_ms: 100\nheartbeat_consumer_ms: 100\n");
  EXPECT_NE(e.find("heartbeat_consumer_ms"), std::string::npos) << e;
  EXPECT_NE(e.find("more than heartbeat_period_ms = 100 ms"), std::string::npos) << e;
  const CanConfig c = from_text("drives:\n  knee: {sdo_request_id: 0x640, sdo_response_id: 0x5C0}\n");
  EXPECT_EQ(c.drives[1].sdo_request_id, 0x640u);
  EXPECT_EQ(c.drives[1].sdo_response_id, 0x5C0u);
  EXPECT_EQ(c.drives[2].sdo_request_id, 0x603u);
  const std::string dup = error_of("drives:\n  hip: {sdo_response_id: 0x182}\n");
  EXPECT_NE(dup.find("unique"), std::string::npos) << dup;
}

TEST(CanConfig, JointSensorPeriodAndIdsAreReadAndChecked) {
  const CanConfig defaults = from_text("{}\n");
  EXPECT_EQ(defaults.joint_sensor_period_cycles, 5);
  EXPECT_EQ(defaults.emcy_inhibit_ms, 100);
  const CanConfig c = from_text("joint_sensor: {period_cycles: 10}\ndrives:\n  knee: {joint_sensor_id: 0x2A0}\n");
  EXPECT_EQ(c.joint_sensor_period_cycles, 10);
  EXPECT_EQ(c.drives[0].joint_sensor_id, 0x281u);
  EXPECT_EQ(c.drives[1].joint_sensor_id, 0x2A0u);
  EXPECT_EQ(c.drives[1].feedback_id, 0x182u);
  EXPECT_EQ(from_text("joint_sensor: {period_cycles: 3}\n").joint_sensor_period_cycles, 3);
  EXPECT_EQ(from_text("joint_sensor: {period_cycles: 256}\n").joint_sensor_period_cycles, 256);
  for (const char* bad : {"2", "257", "0", "-5"}) {
    const std::string e = error_of(std::string("joint_sensor: {period_cycles: ") + bad + "}\n");
    EXPECT_NE(e.find("test.yaml"), std::string::npos) << e;
    EXPECT_NE(e.find("joint_sensor.period_cycles"), std::string::npos) << e;
    EXPECT_NE(e.find(bad), std::string::npos) << e;
    EXPECT_NE(e.find("[3, 256]"), std::string::npos) << e;
  }
  EXPECT_NE(error_of("joint_sensor: {period: 5}\n").find("unknown key"), std::string::npos);
  // The joint-sensor ids take part in the duplicate check, against every other id.
  for (const char* clash : {"drives:\n  knee: {joint_sensor_id: 0x281}\n", "drives:\n  hip: {joint_sensor_id: 0x182}\n",
                            "drives:\n  ankle: {joint_sensor_id: 0x200}\n", "drives:\n  hip: {joint_sensor_id: 0x000}\n",
                            "drives:\n  hip: {feedback_id: 0x283}\n",
                            "drives:\n  hip: {joint_sensor_id: 0x080}\nsync: {enabled: true}\n"}) {
    EXPECT_NE(error_of(clash).find("CAN ids must be unique"), std::string::npos) << clash;
  }
  EXPECT_NE(error_of("drives:\n  hip: {joint_sensor_id: 0x800}\n").find("drives.hip.joint_sensor_id"), std::string::npos);
}

TEST(CanConfig, ErrorsNameFileKeyValueAndRange) {
  const std::string e1 = error_of("drives:\n  knee: {node_id: 128}\n");
  EXPECT_NE(e1.find("test.yaml"), std::string::npos) << e1;
  EXPECT_NE(e1.find("drives.knee.node_id"), std::string::npos) << e1;
  EXPECT_NE(e1.find("128"), std::string::npos) << e1;
  EXPECT_NE(e1.find("[1, 127]"), std::string::npos) << e1;
  const std::string e2 = error_of("command_id: 0x800\n");
  EXPECT_NE(e2.find("command_id"), std::string::npos) << e2;
  EXPECT_NE(e2.find("2047"), std::string::npos) << e2;
  EXPECT_NE(error_of("bitrate: 500000\n").find("unknown key"), std::string::npos);
  EXPECT_NE(error_of("drives:\n  hipp: {node_id: 1}\n").find("unknown key"), std::string::npos);
  EXPECT_NE(error_of("drives:\n  hip: {node_id: 2}\n").find("node ids must be unique"), std::string::npos);
  EXPECT_NE(error_of("drives:\n  knee: {feedback_id: 0x181}\n").find("CAN ids must be unique"), std::string::npos);
  EXPECT_NE(error_of("command_id: 0x000\n").find("CAN ids must be unique"), std::string::npos);
  EXPECT_NE(error_of("sync: {enabled: true, id: 0x200}\n").find("CAN ids must be unique"), std::string::npos);
  EXPECT_NE(error_of("feedback_timeout_cycles: 0\n").find("feedback_timeout_cycles"), std::string::npos);
}

TEST(CanConfig, BoardYamlLeadsToItsCanYaml) {
  const fs::path dir = fs::temp_directory_path() / ("llrr_can_config_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "board.yaml") << "backend:\n  socketcan:\n    can: can.yaml\n";
  std::ofstream(dir / "can.yaml") << "drives:\n  hip: {node_id: 7}\n";
  const std::string resolved = resolve_can_config_path((dir / "board.yaml").string());
  EXPECT_EQ(fs::path(resolved), dir / "can.yaml");
  EXPECT_EQ(load_can_config(resolved).drives[0].feedback_id, 0x187u);
  EXPECT_EQ(resolve_can_config_path((dir / "can.yaml").string()), (dir / "can.yaml").string());
  std::ofstream(dir / "bad_board.yaml") << "backend:\n  plant: {}\n";
  EXPECT_THROW(resolve_can_config_path((dir / "bad_board.yaml").string()), sim::yaml::ConfigError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace llrr::hal
