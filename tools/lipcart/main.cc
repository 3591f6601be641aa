// lipcart: offline training, synthesis and inspection of speech-animation models.
#include <CLI/CLI.hpp>

#include "commands.h"

int main(int argc, char** argv) {
  CLI::App app{"lipcart: speech animation from timed phones (offline tool)"};
  app.require_subcommand(1);
  int exit_code = 0;
  lipcart::cli::AddTrainCommand(app, &exit_code);
  lipcart::cli::AddSynthCommand(app, &exit_code);
  lipcart::cli::AddInspectCommand(app, &exit_code);
  lipcart::cli::AddCorpusCommand(app, &exit_code);
  lipcart::cli::AddEvalCommand(app, &exit_code);
#ifdef LIPCART_HAVE_SAY
  lipcart::cli::AddSayCommand(app, &exit_code);
#endif
  CLI11_PARSE(app, argc, argv);
  return exit_code;
}
