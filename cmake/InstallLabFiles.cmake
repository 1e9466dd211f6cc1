# Installs config/deploy's lab files into /etc/hx (<prefix>/etc/hx when the
# prefix is not /usr), each with `working_directory: ../..` made the path from
# there to <prefix>/share/hx. Run by `cmake --install` (cmake/HxInstall.cmake)
# with HX_LAB_SOURCE_DIR, HX_LAB_FILES, HX_STAGING_DIR and HX_DATADIR set.
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(etc_dir /etc/hx)
else()
  set(etc_dir "${CMAKE_INSTALL_PREFIX}/etc/hx")
endif()
file(RELATIVE_PATH share_from_etc "${etc_dir}" "${CMAKE_INSTALL_PREFIX}/${HX_DATADIR}/hx")
file(REMOVE_RECURSE "${HX_STAGING_DIR}")
set(staged)
foreach(lab ${HX_LAB_FILES})
  file(READ "${HX_LAB_SOURCE_DIR}/${lab}" text)
  string(REGEX REPLACE "\nworking_directory: \\.\\./\\.\\.[^\n]*"
         "\nworking_directory: ${share_from_etc}   # <prefix>/share/hx: the relative paths below start there" text
         "${text}")
  file(WRITE "${HX_STAGING_DIR}/${lab}" "${text}")
  list(APPEND staged "${HX_STAGING_DIR}/${lab}")
endforeach()
# file(INSTALL) prepends $DESTDIR and records the files in install_manifest.txt.
file(INSTALL DESTINATION "${etc_dir}" TYPE FILE FILES ${staged})
