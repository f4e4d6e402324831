# cmake -DWORK_DIR=<dir> -DCXX=<compiler> -P check_doc_blocks_refuse.cmake
# compile_doc_blocks.cmake has teeth: on small pages of its own (standard library only, so each
# compiles in a moment) it passes what is right and refuses, with the line and the reason, a
# block that does not compile, a program that fails (a namespace-scope initialiser too), an
# unlabelled block, a quote that differs from the test's code and a prologue that is not there.
file(REMOVE_RECURSE ${WORK_DIR})
set(script ${CMAKE_CURRENT_LIST_DIR}/compile_doc_blocks.cmake)
set(fence "```")
set(problems "")

# case(<name> <expected output regex> <README.md text>)
function(case name expect text)
  set(dir ${WORK_DIR}/${name})
  file(WRITE ${dir}/src/README.md "${text}")
  file(MAKE_DIRECTORY ${dir}/src/docs)
  file(WRITE ${dir}/src/tests/quoted.cpp "// --8<-- [start:snippet]\nint quoted = 1;\n// --8<-- [end:snippet]\n")
  execute_process(COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${dir}/src -DWORK_DIR=${dir}/blocks -DCXX=${CXX} -DINCLUDES= -P ${script}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(expect STREQUAL "pass")
    if(NOT rc EQUAL 0)
      set(problems ${problems} "${name}: refused a right page:\n${out}${err}" PARENT_SCOPE)
    endif()
  elseif(rc EQUAL 0 OR NOT "${out}${err}" MATCHES "${expect}")
    set(problems ${problems} "${name}: expected a refusal matching '${expect}', got (${rc}):\n${out}${err}" PARENT_SCOPE)
  endif()
endfunction()

case(right "pass" "Text.

<!-- doc-test: name=numbers, quotes=tests/quoted.cpp#snippet -->
${fence}cpp
#include <vector>
int quoted = 1;
std::vector<int> numbers{1, 2};
${fence}

<!-- doc-test: body, after=numbers, given: int given = 1; -->
${fence}c++
if (numbers.size() != 2 || given != 1 || quoted != 1) return 1;
${fence}

${fence}sh
echo a shell block is left out
${fence}
")
case(no_compile "README.md:2: does not compile" "
${fence}cpp
int main() { return undeclared; }
${fence}
")
case(missing_include "README.md:2: does not compile" "
${fence}cpp
int main() { std::vector<int> v; return int(v.size()); }
${fence}
")
case(program_fails "README.md:2: compiles, but its program fails" "
${fence}cpp
int main() { return 3; }
${fence}
")
case(initialiser_throws "README.md:2: compiles, but its program fails" "
${fence}cpp
#include <stdexcept>
int f() { throw std::runtime_error(\"a parameter out of range\"); }
const int x = f();
${fence}
")
case(unlabelled "README.md:2: the block names no language" "
${fence}
int x;
${fence}
")
case(quote_differs "README.md:3: does not hold tests/quoted.cpp's snippet 'snippet' verbatim" "
<!-- doc-test: quotes=tests/quoted.cpp#snippet -->
${fence}cpp
int quoted = 2;
${fence}
")
case(no_prologue "README.md:3: after=missing names no block" "
<!-- doc-test: body, after=missing -->
${fence}cpp
return 0;
${fence}
")

if(problems)
  list(JOIN problems "\n" text)
  message(FATAL_ERROR "compile_doc_blocks.cmake:\n${text}")
endif()
message(STATUS "compile_doc_blocks.cmake passes the right page and refuses 7 broken ones")
