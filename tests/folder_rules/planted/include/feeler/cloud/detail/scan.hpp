// A folder's private helper.
#pragma once
