# A man page from a program's --help: cmake -DPROGRAM=exe -DNAME=name
# -DBUILD_DIR=dir -DPREFIX=prefix -DOUT=file.1 -DVERSION=v -P HelpToMan.cmake
# Run at install time (cmake/HxInstall.cmake) on the build tree's program:
# the defaults it prints name BUILD_DIR (its share/hx links), written here as
# PREFIX, where the installed program finds them. For the hx command, the
# --help of each subcommand follows as its own section.
execute_process(COMMAND ${PROGRAM} --help OUTPUT_VARIABLE help ERROR_VARIABLE help_error RESULT_VARIABLE code)
if(NOT code EQUAL 0)
  message(FATAL_ERROR "${PROGRAM} --help exited with ${code}: ${help_error}")
endif()

function(roff_escape text out)
  string(REPLACE "${BUILD_DIR}" "${PREFIX}" text "${text}")
  string(REPLACE "\\" "\\e" text "${text}")
  string(REGEX REPLACE "(^|\n)([.'])" "\\1\\\\&\\2" text "${text}")  # a line starting with . or ' is no request
  set(${out} "${text}" PARENT_SCOPE)
endfunction()

roff_escape("${help}" body)
string(TOUPPER "${NAME}" title)
string(TIMESTAMP today "%Y-%m-%d" UTC)
set(page ".TH ${title} 1 \"${today}\" \"hx ${VERSION}\" \"hx\"\n.SH NAME\n${NAME} \\- an hx program (docs in ${PREFIX}/share/doc/hx)\n")
string(APPEND page ".SH DESCRIPTION\nThe text of \\fB${NAME} --help\\fR:\n.PP\n.nf\n${body}\n.fi\n")
if(NAME STREQUAL "hx")
  # The subcommands are the indented first words after "Subcommands:" in CLI11's help.
  string(REGEX MATCH "Subcommands:\n(.*)" subcommands_block "${help}")
  string(REGEX MATCHALL "\n  [a-z-]+" subcommands "\n${CMAKE_MATCH_1}")
  foreach(subcommand ${subcommands})
    string(STRIP "${subcommand}" subcommand)
    execute_process(COMMAND ${PROGRAM} ${subcommand} --help OUTPUT_VARIABLE sub_help RESULT_VARIABLE code)
    if(code EQUAL 0)
      roff_escape("${sub_help}" sub_body)
      string(APPEND page ".SH HX ${subcommand}\n.nf\n${sub_body}\n.fi\n")
    endif()
  endforeach()
endif()
string(APPEND page ".SH SEE ALSO\nhx(1), ${PREFIX}/share/doc/hx/README.md, ${PREFIX}/share/doc/hx/install.md\n")
file(WRITE "${OUT}" "${page}")
