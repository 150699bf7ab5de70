# Warnings for our own targets only; third-party headers are included as SYSTEM.
function(lasergrasp_warnings target)
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wno-deprecated-copy)
endfunction()
