# The API reference (rosdoc_lite, Doxygen): the headers of include/ and the pages of docs/, with
# README.md as the main page; the tests, the build folder and the scripts' private workspace left out.
- builder: doxygen
  name: C++ API
  output_dir: c++
  file_patterns: '*.h *.md'
  exclude_patterns: '*/test/* */build/* */.ws/*'
  use_mdfile_as_mainpage: README.md
  javadoc_autobrief: 'YES'
  multiline_cpp_is_brief: 'YES'
  tab_size: '2'
