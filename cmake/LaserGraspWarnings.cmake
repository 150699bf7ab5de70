# Warnings for our own targets only; third-party headers are included as SYSTEM.
# LASERGRASP_WERROR (on in CI, tools/build.sh) turns them into errors.
option(LASERGRASP_WERROR "Treat the project's warnings as errors" OFF)

function(lasergrasp_warnings target)
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wshadow -Wnon-virtual-dtor
                           -Wno-deprecated-copy)
    if(LASERGRASP_WERROR)
        target_compile_options(${target} PRIVATE -Werror)
    endif()
endfunction()
