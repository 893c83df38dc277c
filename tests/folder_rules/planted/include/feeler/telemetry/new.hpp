// Planted: a new folder without a row in the table.
#pragma once
