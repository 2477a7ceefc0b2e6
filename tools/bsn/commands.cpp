// The table of bsn subcommands: one line per subcommand.
#include "bsn/commands.hpp"

namespace bsn::tools {

void RegisterFrameCommand(CLI::App& aApp);
void RegisterPhyDemoCommand(CLI::App& aApp);
void RegisterMonitorCommand(CLI::App& aApp);
void RegisterRecordCommand(CLI::App& aApp);
void RegisterReplayCommand(CLI::App& aApp);
void RegisterExportCommand(CLI::App& aApp);
void RegisterNodeCommand(CLI::App& aApp);
void RegisterFusionCommand(CLI::App& aApp);
void RegisterCalibCommand(CLI::App& aApp);
void RegisterBenchCommand(CLI::App& aApp);
void RegisterSimCommand(CLI::App& aApp);
void RegisterSimStreamScheme(CLI::App& aApp);
void RegisterRangetestCommand(CLI::App& aApp);
void RegisterViewCommand(CLI::App& aApp);

void RegisterAllCommands(CLI::App& aApp) {
  (void)aApp;
  RegisterFrameCommand(aApp);
  RegisterPhyDemoCommand(aApp);
  RegisterMonitorCommand(aApp);
  RegisterRecordCommand(aApp);
  RegisterReplayCommand(aApp);
  RegisterExportCommand(aApp);
  RegisterNodeCommand(aApp);
  RegisterFusionCommand(aApp);
  RegisterCalibCommand(aApp);
  RegisterBenchCommand(aApp);
  RegisterSimCommand(aApp);
  RegisterSimStreamScheme(aApp);
  RegisterRangetestCommand(aApp);
  RegisterViewCommand(aApp);
}

}  // namespace bsn::tools
